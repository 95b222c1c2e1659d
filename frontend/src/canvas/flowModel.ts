/**
 * Document -> diagram-library shapes. The only place that knows how the document becomes the
 * nodes and edges of @xyflow/react; pure so that it is unit-tested.
 */

import type { Edge, Node } from "@xyflow/react";
import { elementLabel, type ModelDocument } from "../core/document";
import { causalKind, type CausalKind } from "../core/geometry";
import type { Analysis, Selection } from "../core/store";

export interface ElementNodeData extends Record<string, unknown> {
  label: string;
  type: string;
  junction: boolean;
  /** A junction's label (e.g. "omegaA"), shown small under its 0 or 1. */
  caption: string | null;
  description: string | null;
  /** Most severe diagnostic naming this element, if any. */
  problem: "error" | "warning" | null;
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

export type ElementNode = Node<ElementNodeData, "element">;

/**
 * Canvas units per document unit. Document layouts space elements about 100 units apart; the
 * canvas spreads them so that labels large enough for a projector do not overlap.
 */
export const LAYOUT_SCALE = 1.25;

export function toFlow(p: { x: number; y: number }): { x: number; y: number } {
  return { x: p.x * LAYOUT_SCALE, y: p.y * LAYOUT_SCALE };
}

export function fromFlow(p: { x: number; y: number }): { x: number; y: number } {
  return { x: p.x / LAYOUT_SCALE, y: p.y / LAYOUT_SCALE };
}
export type BondEdge = Edge<BondEdgeData, "bond">;

export function toNodes(
  doc: ModelDocument,
  selection: Selection,
  analysis: Analysis | null,
  measured: Record<string, { width: number; height: number }>,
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
    const node: ElementNode = {
      id: e.id,
      type: "element",
      position: toFlow(doc.layout.elements?.[e.id] ?? { x: 0, y: 0 }),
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
    if (measured[e.id]) node.measured = measured[e.id];
    return node;
  });
}

export function toEdges(doc: ModelDocument, selection: Selection, analysis: Analysis | null): BondEdge[] {
  const selected = new Set(selection.bonds);
  const elements = new Set(doc.elements.map((e) => e.id));
  return doc.bonds
    .filter((b) => elements.has(b.from) && elements.has(b.to))
    .map((b) => {
      const end = analysis?.causality?.[b.id];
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
