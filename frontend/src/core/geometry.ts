/**
 * Bond glyphs as pure functions: the bond's line, its half-arrow (power direction, at `to`) and
 * its causal stroke (perpendicular bar at the end the server names), as SVG path strings.
 * The canvas only draws what these return.
 *
 * Screen coordinates: x to the right, y down.
 */

import type { Point } from "./document";

/**
 * Canvas units per document unit. Document layouts space elements about 100 units apart; the
 * canvas spreads them so that labels large enough for a projector do not overlap.
 */
export const LAYOUT_SCALE = 1.25;

/** A node's box on the canvas: its centre and size. */
export interface Box {
  cx: number;
  cy: number;
  width: number;
  height: number;
}

export interface GlyphOptions {
  /** Space left between a node's box and the bond's end. */
  gap: number;
  /** Length of the half-arrow's barb along the bond. */
  arrowLength: number;
  /** How far the barb stands off the line. */
  arrowWidth: number;
  /** Half the length of the causal stroke. */
  strokeHalf: number;
  /** How far the bond's id stands off its line, on the side away from the barb. */
  labelOffset: number;
}

export const DEFAULT_GLYPH: GlyphOptions = { gap: 6, arrowLength: 18, arrowWidth: 10, strokeHalf: 12, labelOffset: 14 };

export interface BondGlyph {
  start: Point;
  end: Point;
  /** Unit vector from start to end. */
  direction: Point;
  /** Unit normal on the side of the half-arrow's barb. */
  normal: Point;
  line: string;
  halfArrow: string;
  /** Causal stroke, or null when no end was given. */
  stroke: string | null;
  /** Where to put the bond's id: the midpoint, set off on the side away from the barb. */
  labelAt: Point;
  /** For a bond routed through bends: every point of its line, from start to end. */
  points?: Point[];
}

const fmt = (v: number) => {
  const r = Math.round(v * 100) / 100;
  return Object.is(r, -0) ? "0" : String(r);
};
const pt = (p: Point) => `${fmt(p.x)} ${fmt(p.y)}`;

/**
 * Where the ray from a box's centre in direction `d` (a unit vector) leaves the box, pushed out
 * by `gap`.
 */
export function boxExit(box: Box, d: Point, gap = 0): Point {
  const hw = box.width / 2;
  const hh = box.height / 2;
  const tx = Math.abs(d.x) > 1e-12 ? hw / Math.abs(d.x) : Infinity;
  const ty = Math.abs(d.y) > 1e-12 ? hh / Math.abs(d.y) : Infinity;
  const t = Math.min(tx, ty) + gap;
  return { x: box.cx + d.x * t, y: box.cy + d.y * t };
}

/** The straight-line path from a to b. */
export function linePath(a: Point, b: Point): string {
  return `M ${pt(a)} L ${pt(b)}`;
}

/**
 * The half-arrow at `end` of a bond running in unit direction `u`: one barb, on the side of the
 * normal `n` (the left of the direction of travel as seen on screen).
 */
export function halfArrowPath(end: Point, u: Point, n: Point, o: GlyphOptions = DEFAULT_GLYPH): string {
  const barb = { x: end.x - u.x * o.arrowLength + n.x * o.arrowWidth, y: end.y - u.y * o.arrowLength + n.y * o.arrowWidth };
  return `M ${pt(end)} L ${pt(barb)}`;
}

/** The causal stroke: a bar across the bond at point `at`, perpendicular to it. */
export function causalStrokePath(at: Point, n: Point, o: GlyphOptions = DEFAULT_GLYPH): string {
  const a = { x: at.x + n.x * o.strokeHalf, y: at.y + n.y * o.strokeHalf };
  const b = { x: at.x - n.x * o.strokeHalf, y: at.y - n.y * o.strokeHalf };
  return `M ${pt(a)} L ${pt(b)}`;
}

/**
 * The whole glyph of a bond between two boxes. `strokeAt` is the end bearing the causal stroke
 * (as the analysis reports it), or null when causality is unknown. Returns null when the boxes
 * share a centre (no direction to draw).
 */
export function bondGlyph(
  from: Box,
  to: Box,
  strokeAt: "from" | "to" | null,
  o: GlyphOptions = DEFAULT_GLYPH,
): BondGlyph | null {
  const dx = to.cx - from.cx;
  const dy = to.cy - from.cy;
  const len = Math.hypot(dx, dy);
  if (len < 1e-9) return null;
  const u = { x: dx / len, y: dy / len };
  // Left of the direction of travel on screen (y down): for a bond to the right, the barb is above.
  const n = { x: u.y, y: -u.x };
  const start = boxExit(from, u, o.gap);
  const end = boxExit(to, { x: -u.x, y: -u.y }, o.gap);
  const mid = { x: (start.x + end.x) / 2, y: (start.y + end.y) / 2 };
  return {
    start,
    end,
    direction: u,
    normal: n,
    line: linePath(start, end),
    halfArrow: halfArrowPath(end, u, n, o),
    stroke: strokeAt === null ? null : causalStrokePath(strokeAt === "to" ? end : start, n, o),
    labelAt: { x: mid.x - n.x * o.labelOffset, y: mid.y - n.y * o.labelOffset },
  };
}

/** The path through points: `M a L b L c ...`. */
export function polylinePath(points: Point[]): string {
  return points.map((p, i) => `${i === 0 ? "M" : "L"} ${pt(p)}`).join(" ");
}

const unit = (a: Point, b: Point): Point | null => {
  const dx = b.x - a.x;
  const dy = b.y - a.y;
  const len = Math.hypot(dx, dy);
  return len < 1e-9 ? null : { x: dx / len, y: dy / len };
};

/**
 * The glyph of a bond routed through points `via` (a laid-out graph's bends around other
 * nodes): the line leaves `from` towards the first point and comes into `to` from the last;
 * the half-arrow lies along the last leg and a stroke across the leg at its end. Without points
 * it is `bondGlyph`.
 */
export function routedBondGlyph(
  from: Box,
  to: Box,
  strokeAt: "from" | "to" | null,
  via: Point[],
  o: GlyphOptions = DEFAULT_GLYPH,
): BondGlyph | null {
  if (via.length === 0) return bondGlyph(from, to, strokeAt, o);
  const first = unit({ x: from.cx, y: from.cy }, via[0]);
  const lastLeg = unit(via[via.length - 1], { x: to.cx, y: to.cy });
  if (!first || !lastLeg) return bondGlyph(from, to, strokeAt, o);
  const start = boxExit(from, first, o.gap);
  const end = boxExit(to, { x: -lastLeg.x, y: -lastLeg.y }, o.gap);
  const n = { x: lastLeg.y, y: -lastLeg.x };
  const n0 = { x: first.y, y: -first.x };
  const points = [start, ...via, end];
  // The label at the middle of the middle leg, set off on the side away from the barb.
  const k = Math.floor((points.length - 1) / 2);
  const a = points[k];
  const b = points[k + 1];
  const legN = unit(a, b) ?? lastLeg;
  const mid = { x: (a.x + b.x) / 2, y: (a.y + b.y) / 2 };
  return {
    start,
    end,
    direction: lastLeg,
    normal: n,
    line: polylinePath(points),
    halfArrow: halfArrowPath(end, lastLeg, n, o),
    stroke: strokeAt === null ? null : strokeAt === "to" ? causalStrokePath(end, n, o) : causalStrokePath(start, n0, o),
    labelAt: { x: mid.x - legN.y * o.labelOffset, y: mid.y + legN.x * o.labelOffset },
    points,
  };
}

/** Kinds of causality a bond can show; the canvas and the legend colour them alike. */
export type CausalKind = "integral" | "derivative" | "conflict" | "unknown";

/**
 * How a bond's causality should be shown, from the analysis: `conflict` when a diagnostic of a
 * causal conflict names it, `derivative` when a derivative-causality diagnostic names it, else
 * `integral` when it has a stroke, else `unknown`.
 */
export function causalKind(
  bondId: string,
  causality: Record<string, string> | undefined,
  diagnostics: { code: string; bonds?: string[]; severity?: string }[] | undefined,
): CausalKind {
  const named = (diagnostics ?? []).filter((d) => d.bonds?.includes(bondId));
  if (named.some((d) => /conflict/.test(d.code))) return "conflict";
  if (named.some((d) => /derivative/.test(d.code))) return "derivative";
  if (causality && (causality[bondId] === "from" || causality[bondId] === "to")) return "integral";
  if (named.some((d) => d.severity === "error")) return "conflict";
  return "unknown";
}

/** Line widths of a bond's glyph (px on the canvas at zoom 1). */
export interface BondWidths {
  /** The bond's line, each of the two lines of a vector bond, and the half-arrow. */
  line: number;
  /** The causal stroke. */
  stroke: number;
  /** The bond id's distance from a scalar bond's line (its type is larger in presenter mode). */
  label: number;
  /**
   * The side of the square around a module's port point where a bond stops, so that its causal
   * stroke and half-arrow stand clear of the port's marker (canvas/modules.css: 0.9em of the
   * block's type, plus the vector ring).
   */
  port: number;
}

/** The editor's widths, and presenter mode's (a projector, read from the back of the room). */
export const BOND_WIDTHS: Record<"editor" | "presenter", BondWidths> = {
  editor: { line: 3, stroke: 5, label: 14, port: 26 },
  presenter: { line: 5, stroke: 8, label: 18, port: 31 },
};

/** Glyph options for a bond drawn with these widths: a vector bond's id clears both its lines. */
export function glyphOptions(w: BondWidths, vector: boolean): GlyphOptions {
  return { ...DEFAULT_GLYPH, labelOffset: w.label + (vector ? 1.5 * w.line : 0) };
}

/**
 * The two lines of a vector bond (dimension > 1) from `start` to `end`, set off either side of
 * the centre line along the unit normal `n`. The gap between the lines grows with their width
 * (it is one line width), so thick lines stay two lines.
 */
export function vectorBondLines(start: Point, end: Point, n: Point, lineWidth: number): [string, string] {
  const off = lineWidth; // centre to centre: two widths; gap between the edges: one width
  const shift = (p: Point, s: number) => ({ x: p.x + n.x * off * s, y: p.y + n.y * off * s });
  return [linePath(shift(start, 1), shift(end, 1)), linePath(shift(start, -1), shift(end, -1))];
}

/**
 * The two lines of a vector bond routed through bends: the polyline offset to either side by
 * one line width (as `vectorBondLines`), each bend mitred so the lines stay parallel.
 */
export function vectorPolylineLines(points: Point[], lineWidth: number): [string, string] {
  const normals = points.slice(1).map((p, i) => {
    const u = unit(points[i], p) ?? { x: 1, y: 0 };
    return { x: u.y, y: -u.x };
  });
  const offsetAt = (i: number): Point => {
    const a = normals[Math.max(0, i - 1)];
    const b = normals[Math.min(normals.length - 1, i)];
    const m = { x: a.x + b.x, y: a.y + b.y };
    const len = Math.hypot(m.x, m.y);
    if (len < 1e-9) return a;
    const mitre = { x: m.x / len, y: m.y / len };
    const cos = mitre.x * a.x + mitre.y * a.y; // 1 on a straight run, smaller at a sharp bend
    const k = 1 / Math.max(cos, 0.3);
    return { x: mitre.x * k, y: mitre.y * k };
  };
  const side = (s: number) => polylinePath(points.map((p, i) => {
    const n = offsetAt(i);
    return { x: p.x + n.x * lineWidth * s, y: p.y + n.y * lineWidth * s };
  }));
  return [side(1), side(-1)];
}
