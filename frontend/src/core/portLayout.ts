/**
 * Where a module block's ports sit on its border, as pure functions.
 *
 * A port with bonds goes on the side that faces the elements at their other ends (so bonds do
 * not cross the block); a port without bonds goes to its home side, left and right in turn, in
 * the order the module lists its ports. Ports on a side are spread evenly, ordered as their
 * neighbours are, so that bonds to one side do not cross each other.
 *
 * Screen coordinates: x to the right, y down. Offsets are fractions of the side's length, so the
 * block may be any size (the canvas measures it) and the ports stay on its border.
 */

import type { Box } from "./geometry";
import type { Point } from "./document";
import { own } from "./keys";

export type Side = "left" | "right" | "top" | "bottom";

export interface PortPlacement {
  name: string;
  side: Side;
  /** Position along the side, from 0 (top or left end) to 1 (bottom or right end). */
  at: number;
}

export interface PortsLayout {
  ports: PortPlacement[];
  /** Ports on the busiest of the left and right sides, and of the top and bottom sides. */
  rows: number;
  columns: number;
}

/** How much nearer to vertical than horizontal a neighbour must be to take a top or bottom port. */
const VERTICAL_BIAS = 2;

/** The side of a box facing direction `d` (from the box's centre), preferring left and right. */
export function sideFacing(d: Point): Side {
  if (Math.abs(d.y) > VERTICAL_BIAS * Math.abs(d.x)) return d.y < 0 ? "top" : "bottom";
  return d.x < 0 ? "left" : "right";
}

/**
 * Place the ports of a block centred at `centre`. `towards` gives, for a port with bonds, the
 * centres of the elements at their other ends.
 */
export function placePorts(names: string[], centre: Point, towards: Record<string, Point[]> = {}): PortsLayout {
  const sides = new Map<Side, { name: string; key: number; index: number }[]>();
  names.forEach((name, index) => {
    const near = own(towards, name) ?? [];
    let side: Side;
    let key: number;
    if (near.length > 0) {
      const m = { x: near.reduce((s, p) => s + p.x, 0) / near.length, y: near.reduce((s, p) => s + p.y, 0) / near.length };
      side = sideFacing({ x: m.x - centre.x, y: m.y - centre.y });
      key = side === "left" || side === "right" ? m.y : m.x;
    } else {
      side = index % 2 === 0 ? "left" : "right";
      key = Infinity; // after the ports with bonds, in the module's order
    }
    if (!sides.has(side)) sides.set(side, []);
    sides.get(side)!.push({ name, key, index });
  });
  const ports: PortPlacement[] = [];
  for (const [side, list] of sides) {
    list.sort((p, q) => (p.key === q.key ? p.index - q.index : p.key - q.key));
    list.forEach((p, i) => ports.push({ name: p.name, side, at: (i + 1) / (list.length + 1) }));
  }
  // The module's order, so that the block lists its ports the same way every time.
  ports.sort((p, q) => names.indexOf(p.name) - names.indexOf(q.name));
  const count = (s: Side) => sides.get(s)?.length ?? 0;
  return { ports, rows: Math.max(count("left"), count("right")), columns: Math.max(count("top"), count("bottom")) };
}

/** A port's point on the border of `box`. */
export function portPoint(box: Box, port: Pick<PortPlacement, "side" | "at">): Point {
  const left = box.cx - box.width / 2;
  const top = box.cy - box.height / 2;
  switch (port.side) {
    case "left":
      return { x: left, y: top + port.at * box.height };
    case "right":
      return { x: left + box.width, y: top + port.at * box.height };
    case "top":
      return { x: left + port.at * box.width, y: top };
    case "bottom":
      return { x: left + port.at * box.width, y: top + box.height };
  }
}

/** A port as the anchor of a bond: a box of no size at the port, so the bond ends right at it. */
export function portAnchor(box: Box, port: Pick<PortPlacement, "side" | "at">, clearance = 0): Box {
  const p = portPoint(box, port);
  return { cx: p.x, cy: p.y, width: clearance, height: clearance };
}
