/**
 * The inner graph of a module instance (the answer of `POST /api/modules/inner`) as something to
 * draw: a document of its own (its elements, its bonds attached to elements, positions from the
 * layered layout), plus the module's ports as markers wired to the inner elements they are.
 * Pure and framework-free; the canvas draws it read-only (canvas/InnerCanvas.tsx).
 */

import { elementLabel, emptyDocument, type Bond, type Element, type ModelDocument, type Observer, type Output, type Parameter, type Point } from "./document";
import { LAYOUT_SCALE } from "./geometry";
import { acyclic, columnsOf, layeredLayout, type LayoutEdge, type LayoutNode } from "./layout";
import type { Diagnostic } from "../api/wire";

/** A port of the instance: the inner element (and its port) an outer bond attaches to. */
export interface InnerPort {
  name: string;
  element: string;
  port?: string | null;
  dimension: number;
  /** The outer bonds attached at the port. */
  bonds: string[];
}

/** What `POST /api/modules/inner` answers: the instance's submodel in its own names. */
export interface InnerGraph {
  element: string;
  path: string[];
  type: string;
  module?: string | null;
  /** What the flattened model puts before the inner names (series `link1__M_x.p`). */
  prefix: string;
  description: string;
  parameters: Record<string, Parameter>;
  elements: Element[];
  bonds: Bond[];
  ports: InnerPort[];
  observers?: Observer[];
  outputs?: Record<string, Output>;
  /** Whether the whole model's causality could be assigned. */
  analysed: boolean;
  causality: Record<string, "from" | "to">;
  storage?: Record<string, "integral" | "derivative">;
  diagnostics: Diagnostic[];
}

/** A port marker of the inner view and the dashed wire to the inner element it is. */
export interface InnerPortMarker {
  /** Node id of the marker (`port:O2`), apart from the inner elements' ids. */
  id: string;
  name: string;
  dimension: number;
  /** The inner element and, for a two-port, its port. */
  element: string;
  elementPort: string | null;
  /** Power comes in through the port (most outer bonds at it point into the module). */
  inward: boolean;
  /** The side of its inner element the marker is drawn on: the nearer edge of the graph. */
  side: "left" | "right";
  /** The outer bonds at the port. */
  bonds: string[];
  /** Top-left corner, in document units (as the layout of a document). */
  position: Point;
}

export interface InnerView {
  /** The inner graph as a document (elements, bonds between them, `layout.elements` positions). */
  doc: ModelDocument;
  ports: InnerPortMarker[];
  /** For an inner bond that attaches to one component of a vector junction (`w_z`): that component. */
  notes: Record<string, string>;
  /** Inner bonds left out because an end names nothing inside. */
  dropped: string[];
  /** Where an inner bond bends on its way around the nodes between its ends (canvas units). */
  bends: Record<string, Point[]>;
}

/** The id of the marker of port `name`. */
export const portMarkerId = (name: string) => `port:${name}`;

/** Size a node will about take on the canvas (flow units), from its text: for the layout only. */
export function estimateSize(element: Pick<Element, "id" | "type" | "label">): { width: number; height: number } {
  if (element.type === "0" || element.type === "1") return { width: 58, height: 46 };
  const text = elementLabel(element);
  return { width: Math.round(15.5 * text.length + 32), height: 44 };
}

/**
 * Where an inner bond's end attaches: the element it names, or for a name like `w_z` (one
 * component of the vector junction `w`) that junction and the component.
 */
export function resolveEnd(name: string, elements: Map<string, Element>): { element: string; component: string | null } | null {
  if (elements.has(name)) return { element: name, component: null };
  const cut = name.lastIndexOf("_");
  if (cut <= 0) return null;
  const base = name.slice(0, cut);
  const el = elements.get(base);
  if (!el || (el.type !== "0" && el.type !== "1")) return null;
  return { element: base, component: name.slice(cut + 1) };
}

/**
 * The inner view of a module instance. `outerBonds` are the bonds of the graph the instance sits
 * in (to draw each port on the side its power comes from); without them every port is inward.
 */
export function innerView(inner: InnerGraph, outerBonds: Bond[] = []): InnerView {
  const elements = new Map(inner.elements.map((e) => [e.id, e]));
  const notes: Record<string, string> = {};
  const dropped: string[] = [];
  const bonds: Bond[] = [];
  for (const b of inner.bonds) {
    const from = resolveEnd(b.from, elements);
    const to = resolveEnd(b.to, elements);
    if (!from || !to) {
      dropped.push(b.id);
      continue;
    }
    const nb: Bond = { ...b, from: from.element, to: to.element };
    bonds.push(nb);
    const comps = [from.component && `${from.element}_${from.component}`, to.component && `${to.element}_${to.component}`].filter(Boolean);
    if (comps.length) notes[b.id] = `(${comps.join(", ")})`;
  }
  const outer = new Map(outerBonds.map((b) => [b.id, b]));
  const ports: InnerPortMarker[] = inner.ports.map((p) => {
    const attached = p.bonds.map((id) => outer.get(id)).filter((b): b is Bond => !!b);
    const ins = attached.filter((b) => b.to === inner.element).length;
    return {
      id: portMarkerId(p.name),
      name: p.name,
      dimension: p.dimension,
      element: resolveEnd(p.element, elements)?.element ?? p.element,
      elementPort: p.port ?? null,
      inward: attached.length === 0 || ins * 2 >= attached.length,
      side: "left" as "left" | "right",
      bonds: p.bonds,
      position: { x: 0, y: 0 },
    };
  });

  // The inner elements in columns along the power flow; each port marker beside its element,
  // on the nearer side of the graph (so the module's interface is at its edges, wires short).
  const elementIds = inner.elements.map((e) => e.id);
  const bondEdges: LayoutEdge[] = bonds.map((b) => ({ from: b.from, to: b.to }));
  const elementColumns = columnsOf(elementIds, acyclic(elementIds, bondEdges));
  const last = Math.max(0, ...Object.values(elementColumns));
  const columns: Record<string, number> = {};
  for (const id of elementIds) columns[id] = 2 * elementColumns[id] + 1; // room for a marker column on each side
  const wired = ports.filter((p) => elements.has(p.element));
  for (const p of wired) {
    const c = elementColumns[p.element];
    p.side = (last === 0 ? p.inward : c * 2 < last) ? "left" : "right";
    columns[p.id] = 2 * c + 1 + (p.side === "left" ? -1 : 1);
  }
  ports.filter((p) => !elements.has(p.element)).forEach((p) => (columns[p.id] = 0));
  // Squeeze out the columns nothing is in.
  const used = [...new Set(Object.values(columns))].sort((a, b) => a - b);
  for (const id of Object.keys(columns)) columns[id] = used.indexOf(columns[id]);

  const nodes: LayoutNode[] = [
    ...inner.elements.map((e) => ({ id: e.id, ...estimateSize(e) })),
    ...ports.map((p) => ({ id: p.id, width: Math.round(10 * (p.name.length + 4) + 36), height: 34 })),
  ];
  const edges: LayoutEdge[] = [
    ...bondEdges,
    ...wired.map((p) => (p.side === "left" ? { from: p.id, to: p.element } : { from: p.element, to: p.id })),
  ];
  const layout = layeredLayout(nodes, edges, { columns });
  const bends: Record<string, Point[]> = {};
  bonds.forEach((b, i) => {
    if (layout.bends[i].length) bends[b.id] = layout.bends[i];
  });
  const toDoc = (q: Point) => ({ x: Math.round(q.x / LAYOUT_SCALE), y: Math.round(q.y / LAYOUT_SCALE) });
  const positions: Record<string, Point> = {};
  for (const e of inner.elements) positions[e.id] = toDoc(layout.positions[e.id]);
  for (const p of ports) p.position = toDoc(layout.positions[p.id]);

  const doc: ModelDocument = {
    ...emptyDocument(`${inner.element} (${inner.type})`),
    description: inner.description,
    parameters: inner.parameters,
    elements: inner.elements,
    bonds,
    layout: { elements: positions },
  };
  return { doc, ports, notes, dropped, bends };
}

/** The analysis of the whole model as it concerns the inside, in the shape the canvas reads. */
export function innerAnalysis(inner: InnerGraph): { ok: boolean; causality: Record<string, "from" | "to">; diagnostics: Diagnostic[]; storage?: Record<string, string> } {
  return { ok: inner.analysed, causality: inner.causality, diagnostics: inner.diagnostics, storage: inner.storage };
}

/** The breadcrumb of an opened module: the model, then each instance with its type. */
export function breadcrumb(modelName: string, inner: Pick<InnerGraph, "path" | "type" | "module"> | null, path: string[]): string[] {
  const last = inner && inner.path.join("/") === path.join("/") ? inner : null;
  return [
    modelName,
    ...path.map((id, i) => (i === path.length - 1 && last ? `${id} (${last.type === "module" ? `module ${last.module ?? "?"}` : last.type})` : id)),
  ];
}
