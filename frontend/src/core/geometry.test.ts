import { describe, expect, it } from "vitest";
import { BOND_WIDTHS, bondGlyph, boxExit, causalKind, causalStrokePath, glyphOptions, halfArrowPath, routedBondGlyph, DEFAULT_GLYPH, vectorBondLines, vectorPolylineLines } from "./geometry";

const box = (cx: number, cy: number, width = 40, height = 20) => ({ cx, cy, width, height });

/** Parse "M x y L x y" into numbers. */
function seg(path: string): number[] {
  const m = path.match(/^M (-?[\d.]+) (-?[\d.]+) L (-?[\d.]+) (-?[\d.]+)$/);
  expect(m).not.toBeNull();
  return m!.slice(1).map(Number);
}

describe("boxExit", () => {
  it("leaves through the side the ray hits", () => {
    expect(boxExit(box(0, 0), { x: 1, y: 0 })).toEqual({ x: 20, y: 0 });
    expect(boxExit(box(0, 0), { x: 0, y: -1 })).toEqual({ x: 0, y: -10 });
    const d = { x: Math.SQRT1_2, y: Math.SQRT1_2 };
    const p = boxExit(box(0, 0), d);
    expect(p.y).toBeCloseTo(10); // the short side is hit first
    expect(p.x).toBeCloseTo(10);
  });
  it("adds the gap along the ray", () => {
    expect(boxExit(box(0, 0), { x: -1, y: 0 }, 5)).toEqual({ x: -25, y: 0 });
  });
});

describe("bondGlyph", () => {
  it("runs between the two boxes' edges with the gap", () => {
    const g = bondGlyph(box(0, 0), box(200, 0), null)!;
    expect(seg(g.line)).toEqual([20 + DEFAULT_GLYPH.gap, 0, 180 - DEFAULT_GLYPH.gap, 0]);
    expect(g.stroke).toBeNull();
  });

  it("puts the half-arrow at the `to` end, barb above a bond drawn to the right", () => {
    const g = bondGlyph(box(0, 0), box(200, 0), null)!;
    const [x1, y1, x2, y2] = seg(g.halfArrow);
    expect([x1, y1]).toEqual([g.end.x, g.end.y]);
    expect(x2).toBeCloseTo(g.end.x - DEFAULT_GLYPH.arrowLength);
    expect(y2).toBeCloseTo(-DEFAULT_GLYPH.arrowWidth); // y down: negative is above
  });

  it("turns the barb with the bond: a bond drawn downwards has it on the right of the screen", () => {
    const g = bondGlyph(box(0, 0), box(0, 200), null)!;
    const [, , x2] = seg(g.halfArrow);
    expect(x2).toBeGreaterThan(0);
  });

  it("draws the causal stroke across the bond at the end it is given", () => {
    const g = bondGlyph(box(0, 0), box(200, 0), "to")!;
    const [x1, y1, x2, y2] = seg(g.stroke!);
    expect(x1).toBeCloseTo(g.end.x);
    expect(x2).toBeCloseTo(g.end.x);
    expect(Math.abs(y1 - y2)).toBeCloseTo(2 * DEFAULT_GLYPH.strokeHalf);
    const h = bondGlyph(box(0, 0), box(200, 0), "from")!;
    const [fx1, , fx2] = seg(h.stroke!);
    expect(fx1).toBeCloseTo(h.start.x);
    expect(fx2).toBeCloseTo(h.start.x);
  });

  it("keeps the stroke perpendicular on a diagonal bond", () => {
    const g = bondGlyph(box(0, 0), box(100, 100), "to")!;
    const [x1, y1, x2, y2] = seg(g.stroke!);
    const dot = (x2 - x1) * g.direction.x + (y2 - y1) * g.direction.y;
    expect(Math.abs(dot)).toBeLessThan(0.05);
  });

  it("is null for boxes on the same spot", () => {
    expect(bondGlyph(box(5, 5), box(5, 5), "to")).toBeNull();
  });

  it("puts the label on the side away from the barb", () => {
    const g = bondGlyph(box(0, 0), box(200, 0), null)!;
    expect(g.labelAt.y).toBeGreaterThan(0);
  });
});

describe("routedBondGlyph", () => {
  it("runs through its bends, leaving towards the first and arriving from the last", () => {
    const g = routedBondGlyph(box(0, 0), box(200, 0), "to", [{ x: 100, y: 100 }])!;
    expect(g.line.split(" L ")).toHaveLength(3);
    expect(g.line).toContain("L 100 100 L");
    // it leaves the first box downwards-right, through its bottom side
    expect(g.start.y).toBeCloseTo(10 + DEFAULT_GLYPH.gap * Math.SQRT1_2);
    // the last leg runs up-right: the half-arrow and the stroke lie along it, at the end
    expect(g.direction.x).toBeCloseTo(Math.SQRT1_2);
    expect(g.direction.y).toBeCloseTo(-Math.SQRT1_2);
    const [x1, y1] = seg(g.halfArrow);
    expect([x1, y1]).toEqual([Math.round(g.end.x * 100) / 100, Math.round(g.end.y * 100) / 100]);
    expect(g.stroke).not.toBeNull();
  });

  it("is the straight glyph without bends", () => {
    expect(routedBondGlyph(box(0, 0), box(200, 0), "from", [])).toEqual(bondGlyph(box(0, 0), box(200, 0), "from"));
  });

  it("draws a vector bond's two lines parallel through its bends, one line width either side", () => {
    const g = routedBondGlyph(box(0, 0), box(200, 0), null, [{ x: 100, y: 100 }])!;
    const [a, b] = vectorPolylineLines(g.points!, 3);
    const pts = (d: string) => d.replace(/[ML]/g, " ").trim().split(/\s+/).map(Number);
    const pa = pts(a);
    const pb = pts(b);
    expect(pa).toHaveLength(6);
    // at the start the two lines are 2 x 3 apart, across the first leg (down-right)
    expect(Math.hypot(pa[0] - pb[0], pa[1] - pb[1])).toBeCloseTo(6, 1);
    // at the bend they are further apart (mitred), on either side of the bend point
    expect((pa[2] + pb[2]) / 2).toBeCloseTo(100, 1);
    expect((pa[3] + pb[3]) / 2).toBeCloseTo(100, 1);
    expect(Math.hypot(pa[2] - pb[2], pa[3] - pb[3])).toBeGreaterThan(6);
  });

  it("ends right at a box of no size (a module's port)", () => {
    const g = routedBondGlyph(box(0, 0), { cx: 200, cy: 0, width: 0, height: 0 }, null, [])!;
    expect(g.end).toEqual({ x: 200 - DEFAULT_GLYPH.gap, y: 0 });
  });
});

describe("path helpers", () => {
  it("halfArrowPath and causalStrokePath are plain SVG segments", () => {
    expect(halfArrowPath({ x: 10, y: 0 }, { x: 1, y: 0 }, { x: 0, y: -1 })).toBe("M 10 0 L -8 -10");
    expect(causalStrokePath({ x: 10, y: 0 }, { x: 0, y: -1 })).toBe("M 10 -12 L 10 12");
  });
});

describe("causalKind", () => {
  const diags = [
    { code: "causal-conflict", bonds: ["b1"], severity: "error" },
    { code: "derivative-causality", bonds: ["b2"], severity: "warning" },
  ];
  it("tells conflicts, derivative causality, integral and unknown apart", () => {
    const causality = { b1: "to", b2: "from", b3: "to" };
    expect(causalKind("b1", causality, diags)).toBe("conflict");
    expect(causalKind("b2", causality, diags)).toBe("derivative");
    expect(causalKind("b3", causality, diags)).toBe("integral");
    expect(causalKind("b4", causality, diags)).toBe("unknown");
  });
});

describe("vectorBondLines", () => {
  /** Distance between two parallel segments (from the first's start to the second's line). */
  function apart(a: number[], b: number[]): number {
    const [x1, y1, x2, y2] = a;
    const [u1, v1] = b;
    const len = Math.hypot(x2 - x1, y2 - y1);
    return Math.abs((x2 - x1) * (v1 - y1) - (y2 - y1) * (u1 - x1)) / len;
  }

  it("draws two lines parallel to the bond, either side of its centre line", () => {
    const g = bondGlyph(box(0, 0), box(200, 100), null)!;
    const [a, b] = vectorBondLines(g.start, g.end, g.normal, 3).map(seg);
    // parallel to the bond, and as long
    const dir = (s: number[]) => Math.atan2(s[3] - s[1], s[2] - s[0]);
    expect(dir(a)).toBeCloseTo(Math.atan2(g.end.y - g.start.y, g.end.x - g.start.x));
    expect(dir(b)).toBeCloseTo(dir(a));
    // centred on the bond's line
    expect((a[0] + b[0]) / 2).toBeCloseTo(g.start.x, 1);
    expect((a[1] + b[1]) / 2).toBeCloseTo(g.start.y, 1);
    expect((a[2] + b[2]) / 2).toBeCloseTo(g.end.x, 1);
  });

  it("keeps a gap of at least one line width between the lines, growing with the width", () => {
    const g = bondGlyph(box(0, 0), box(300, 0), null)!;
    const gap = (w: number) => {
      const [a, b] = vectorBondLines(g.start, g.end, g.normal, w).map(seg);
      return apart(a, b) - w; // centre-to-centre distance less a half width each side
    };
    for (const w of [BOND_WIDTHS.editor.line, BOND_WIDTHS.presenter.line, 12]) expect(gap(w)).toBeGreaterThanOrEqual(w - 0.02);
    expect(gap(BOND_WIDTHS.presenter.line)).toBeGreaterThan(gap(BOND_WIDTHS.editor.line));
    // and the causal stroke still spans both lines
    expect(DEFAULT_GLYPH.strokeHalf).toBeGreaterThan(1.5 * BOND_WIDTHS.presenter.line);
  });

  it("sets a vector bond's id off clear of both lines, further in presenter mode", () => {
    const label = (w: (typeof BOND_WIDTHS)["editor"], vector: boolean) => {
      const g = bondGlyph(box(0, 0), box(300, 0), null, glyphOptions(w, vector))!;
      return Math.abs(g.labelAt.y - g.start.y); // a horizontal bond: the offset is vertical
    };
    for (const w of [BOND_WIDTHS.editor, BOND_WIDTHS.presenter]) {
      expect(label(w, false)).toBe(w.label);
      // the outer edge of the farther line is 1.5 widths off the centre line
      expect(label(w, true) - 1.5 * w.line).toBeGreaterThanOrEqual(w.label);
    }
    expect(label(BOND_WIDTHS.presenter, true)).toBeGreaterThan(label(BOND_WIDTHS.editor, true));
  });
});
