/**
 * Document -> diagram-library shapes. The only place that knows how the document becomes the
 * nodes and edges of @xyflow/react; pure so that it is unit-tested.
 */

import type { Edge, Node } from "@xyflow/react";
import { elementLabel, positionOf, type ModelDocument, type Point } from "../core/document";
import { dict, own } from "../core/keys";
import { causalKind, LAYOUT_SCALE, type CausalKind } from "../core/geometry";
import type { Library } from "../core/library";
import { bondsAtPort, isModule, modulePorts, moduleTypeLabel } from "../core/modules";
import { placePorts, type PortPlacement } from "../core/portLayout";
import type { Analysis } from "../api/wire";
import type { Selection } from "../core/store";

/** A port of a module block as the canvas draws it. */
export interface BlockPort extends PortPlacement {
  dimension: number;
  description: string;
  /** Bonds attached at the port. */
  bonds: number;
}

/** What a module block shows besides its id: its type and its ports on its border. */
export interface ModuleBlock {
  typeLabel: string;
  ports: BlockPort[];
  /** Ports on the busiest of the left and right sides (the block is tall enough for them). */
  rows: number;
  /** Ports on the busiest of the top and bottom sides (the block is wide enough for them). */
  columns: number;
}

export interface ElementNodeData extends Record<string, unknown> {
  label: string;
  type: string;
  junction: boolean;
  /** A junction's label (e.g. "omegaA"), shown small under its 0 or 1. */
  caption: string | null;
  description: string | null;
  /** Most severe diagnostic naming this element, if any. */
  problem: "error" | "warning" | null;
  /** For a module: drawn as a block with its ports (node type "module"). */
  module?: ModuleBlock;
  /** Put before every data-testid (the inner view of a module: `inner-`). */
  testPrefix?: string;
  /** Drawn in a view that edits nothing: no knob to draw a bond from. */
  readOnly?: boolean;
}

export interface BondEdgeData extends Record<string, unknown> {
  /** End bearing the causal stroke, as the analysis says. */
  stroke: "from" | "to" | null;
  kind: CausalKind;
  fromPort: string | null;
  toPort: string | null;
  /** 1 for a scalar bond; n for a vector bond (drawn as a double line, with its size). */
  dimension: number;
}

export type ElementNode = Node<ElementNodeData, "element" | "module">;

/** Size assumed for a node the canvas has not measured yet. */
const UNMEASURED = { width: 60, height: 44 };


export { LAYOUT_SCALE };

export function toFlow(p: { x: number; y: number }): { x: number; y: number } {
  return { x: p.x * LAYOUT_SCALE, y: p.y * LAYOUT_SCALE };
}

export function fromFlow(p: { x: number; y: number }): { x: number; y: number } {
  return { x: p.x / LAYOUT_SCALE, y: p.y / LAYOUT_SCALE };
}
export type BondEdge = Edge<BondEdgeData, "bond">;

/** The centre of an element on the canvas (flow coordinates), from its layout and measured size. */
function centreOf(doc: ModelDocument, id: string, measured: Record<string, { width: number; height: number }>): Point {
  const p = toFlow(positionOf(doc, id) ?? { x: 0, y: 0 });
  const size = own(measured, id) ?? UNMEASURED;
  return { x: p.x + size.width / 2, y: p.y + size.height / 2 };
}

/** A module's block: its ports placed on the sides that face the elements they are bonded to. */
export function moduleBlock(
  doc: ModelDocument,
  library: Library,
  id: string,
  measured: Record<string, { width: number; height: number }>,
): ModuleBlock | undefined {
  const element = doc.elements.find((e) => e.id === id);
  if (!element || !isModule(element, library)) return undefined;
  const ports = modulePorts(doc, library, element);
  const towards = dict<Point[]>();
  const bonded = dict<number>();
  for (const p of ports) {
    const bonds = bondsAtPort(doc, id, p.name);
    bonded[p.name] = bonds.length;
    towards[p.name] = bonds.map((b) => centreOf(doc, b.from === id ? b.to : b.from, measured));
  }
  const layout = placePorts(ports.map((p) => p.name), centreOf(doc, id, measured), towards);
  return {
    typeLabel: moduleTypeLabel(element),
    ports: layout.ports.map((pl, i) => ({ ...pl, dimension: ports[i].dimension, description: ports[i].description, bonds: bonded[pl.name] })),
    rows: layout.rows,
    columns: layout.columns,
  };
}

export function toNodes(
  doc: ModelDocument,
  selection: Selection,
  analysis: Analysis | null,
  measured: Record<string, { width: number; height: number }>,
  library: Library = dict(),
): ElementNode[] {
  const selected = new Set(selection.elements);
  const problems = new Map<string, "error" | "warning">();
  for (const d of analysis?.diagnostics ?? []) {
    // An element not yet bonded is work in progress while drawing, not an error to shout about.
    const severity = d.code === "dangling-port" ? "warning" : d.severity;
    for (const id of d.elements ?? []) {
      if (severity === "error") problems.set(id, "error");
      else if (severity === "warning" && !problems.has(id)) problems.set(id, "warning");
    }
  }
  return doc.elements.map((e) => {
    const block = moduleBlock(doc, library, e.id, measured);
    const node: ElementNode = {
      id: e.id,
      type: block ? "module" : "element",
      position: toFlow(positionOf(doc, e.id) ?? { x: 0, y: 0 }),
      selected: selected.has(e.id),
      data: {
        label: elementLabel(e),
        type: e.type,
        junction: e.type === "0" || e.type === "1",
        caption: (e.type === "0" || e.type === "1") && e.label ? e.label : null,
        description: e.description || null,
        problem: problems.get(e.id) ?? null,
      },
    };
    if (block) {
      node.data.label = e.label && e.label.trim() !== "" ? e.label : e.id;
      node.data.module = block;
    }
    const size = own(measured, e.id);
    if (size) node.measured = size;
    return node;
  });
}

export function toEdges(doc: ModelDocument, selection: Selection, analysis: Analysis | null): BondEdge[] {
  const selected = new Set(selection.bonds);
  const elements = new Set(doc.elements.map((e) => e.id));
  return doc.bonds
    .filter((b) => elements.has(b.from) && elements.has(b.to))
    .map((b) => {
      const end = own(analysis?.causality, b.id);
      return {
        id: b.id,
        type: "bond",
        source: b.from,
        target: b.to,
        selected: selected.has(b.id),
        data: {
          stroke: end === "from" || end === "to" ? end : null,
          kind: causalKind(b.id, analysis?.causality, analysis?.diagnostics),
          fromPort: b.from_port ?? null,
          toPort: b.to_port ?? null,
          dimension: b.dimension ?? 1,
        },
      };
    });
}

/** Colours of the causal kinds, shared by the bonds and the legend. */
export const KIND_COLOURS: Record<CausalKind, string> = {
  integral: "#1f4e9c",
  derivative: "#c25e00",
  conflict: "#d0021b",
  unknown: "#6b7280",
};

export const KIND_LABELS: Record<CausalKind, string> = {
  integral: "causal (integral / assigned)",
  derivative: "derivative causality",
  conflict: "causal conflict",
  unknown: "not yet analysed",
};
