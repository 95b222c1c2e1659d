/**
 * A classroom overlay (core/overlay.ts) laid over the canvas's nodes and edges: strokes replaced,
 * elements and bonds highlighted, wrong strokes marked, bond ends made clickable. Pure.
 */

import type { CanvasOverlay } from "../core/overlay";
import type { BondEdge, ElementNode } from "./flowModel";

/** Extra edge data an overlay sets (read by BondEdgeView). */
export interface OverlayEdgeData {
  /** Position of the bond in the highlighted list (its stroke is drawn after the ones before). */
  highlight?: number;
  mark?: "right" | "wrong";
  reason?: string;
  editable?: boolean;
  /** Another bond is highlighted and this one is not. */
  dim?: boolean;
}

export interface OverlayNodeData {
  highlight?: boolean;
  dim?: boolean;
}

export function overlayNodes(nodes: ElementNode[], overlay: CanvasOverlay | null | undefined): ElementNode[] {
  if (!overlay) return nodes;
  const lit = new Set(overlay.elements ?? []);
  const any = lit.size > 0 || (overlay.bonds?.length ?? 0) > 0;
  return nodes.map((n) => {
    const highlight = lit.has(n.id);
    const extra: OverlayNodeData = { highlight, dim: any && !highlight && overlay.mode !== "exercise" };
    return { ...n, className: highlight ? "bs-lit" : extra.dim ? "bs-dimmed" : undefined, data: { ...n.data, ...extra } };
  });
}

export function overlayEdges(edges: BondEdge[], overlay: CanvasOverlay | null | undefined): BondEdge[] {
  if (!overlay) return edges;
  const order = new Map((overlay.bonds ?? []).map((b, i) => [b, i]));
  const any = order.size > 0 || (overlay.elements?.length ?? 0) > 0;
  return edges.map((e) => {
    if (!e.data) return e;
    const data = { ...e.data } as BondEdge["data"] & OverlayEdgeData;
    if (overlay.strokes) {
      const s = overlay.strokes[e.id] ?? null;
      data.stroke = s;
      // A bond still without its stroke is drawn as not yet analysed; with one, as the analysis says.
      if (s === null) data.kind = "unknown";
      else if (overlay.mode === "exercise") data.kind = "integral";
    }
    const at = order.get(e.id);
    if (at !== undefined) data.highlight = at;
    else if (any && overlay.mode !== "exercise") data.dim = true;
    const mark = overlay.marks?.[e.id];
    if (mark) {
      data.mark = mark.correct ? "right" : "wrong";
      data.reason = mark.reason;
    }
    if (overlay.editable) data.editable = true;
    return { ...e, data };
  });
}
