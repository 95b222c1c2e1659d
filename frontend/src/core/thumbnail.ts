/**
 * A small picture of a graph for the Open dialog, drawn from a model's sketch (the server's
 * `GraphSketch`: element places and bonds as indices, no text): each element a small box, each
 * junction a dot, each bond a line, the whole fitted into a fixed frame. It carries no text of the
 * model at all, so a hostile name has nothing to reach.
 *
 * The geometry only; ui/Thumbnail.tsx draws it as SVG elements.
 */

import type { GraphSketch } from "../api/wire";

/** A node's centre from its layout place (a top-left corner, as the canvas' nodes): half a typical box (document units). */
const BOX_HALF = { x: 30, y: 17 };
const JUNCTION_HALF = 15;
/** The frame's margin (px) and the largest scale (a two-element graph is not blown up to fill it). */
const PAD = 7;
const MAX_SCALE = 0.35;

export interface ThumbnailShapes {
  width: number;
  height: number;
  nodes: { x: number; y: number; junction: boolean }[];
  bonds: { x1: number; y1: number; x2: number; y2: number }[];
  /** A box's half width and height and a junction's radius (px): smaller for a large graph, so marks do not pile up. */
  mark: { halfWidth: number; halfHeight: number; radius: number };
  /** The graph has more than the sketch shows. */
  more: boolean;
}

function centres(sketch: GraphSketch): { x: number; y: number; junction: boolean }[] {
  return sketch.nodes.map((n) => {
    const half = n.junction ? { x: JUNCTION_HALF, y: JUNCTION_HALF } : BOX_HALF;
    const x = Number.isFinite(n.x) ? n.x + half.x : 0;
    const y = Number.isFinite(n.y) ? n.y + half.y : 0;
    return { x, y, junction: n.junction === true };
  });
}

const round = (v: number) => Math.round(v * 10) / 10;

/** Marks as large as the graph's own boxes at this scale, but between 2.5 and 4 px (half width). */
function markSize(scale: number): ThumbnailShapes["mark"] {
  const halfWidth = round(Math.min(4, Math.max(2.5, BOX_HALF.x * scale * 0.45)));
  return { halfWidth, halfHeight: round(halfWidth * 0.7), radius: round(Math.max(1.6, halfWidth * 0.65)) };
}

/** The shapes of a sketch fitted into a `width` x `height` frame (px); nothing for no sketch. */
export function thumbnailShapes(sketch: GraphSketch | null | undefined, width = 96, height = 64): ThumbnailShapes {
  const empty: ThumbnailShapes = { width, height, nodes: [], bonds: [], mark: markSize(MAX_SCALE), more: !!sketch?.more };
  if (!sketch || !Array.isArray(sketch.nodes) || sketch.nodes.length === 0) return empty;
  const at = centres(sketch);
  const xs = at.map((p) => p.x);
  const ys = at.map((p) => p.y);
  const [minX, maxX, minY, maxY] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
  const scale = Math.min(MAX_SCALE, (width - 2 * PAD) / Math.max(maxX - minX, 1e-9), (height - 2 * PAD) / Math.max(maxY - minY, 1e-9));
  // Centred in the frame.
  const dx = width / 2 - ((minX + maxX) / 2) * scale;
  const dy = height / 2 - ((minY + maxY) / 2) * scale;
  const nodes = at.map((p) => ({ x: round(p.x * scale + dx), y: round(p.y * scale + dy), junction: p.junction }));
  const bonds = (Array.isArray(sketch.bonds) ? sketch.bonds : [])
    .filter(([a, b]) => Number.isInteger(a) && Number.isInteger(b) && a >= 0 && b >= 0 && a < nodes.length && b < nodes.length)
    .map(([a, b]) => ({ x1: nodes[a].x, y1: nodes[a].y, x2: nodes[b].x, y2: nodes[b].y }));
  return { width, height, nodes, bonds, mark: markSize(scale), more: !!sketch.more };
}
