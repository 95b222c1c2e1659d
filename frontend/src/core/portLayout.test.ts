import { describe, expect, it } from "vitest";
import { placePorts, portAnchor, portPoint, sideFacing } from "./portLayout";

const byName = (l: ReturnType<typeof placePorts>) => Object.fromEntries(l.ports.map((p) => [p.name, p]));

describe("port layout", () => {
  it("faces a port towards what it is bonded to, preferring the left and right sides", () => {
    expect(sideFacing({ x: -5, y: 1 })).toBe("left");
    expect(sideFacing({ x: 5, y: -4 })).toBe("right");
    expect(sideFacing({ x: 1, y: -5 })).toBe("top");
    expect(sideFacing({ x: -1, y: 5 })).toBe("bottom");
  });

  it("puts ports without bonds left and right in turn, spread evenly, in the module's order", () => {
    const l = placePorts(["A", "B", "omega", "com"], { x: 0, y: 0 });
    const p = byName(l);
    expect([p.A.side, p.B.side, p.omega.side, p.com.side]).toEqual(["left", "right", "left", "right"]);
    expect([p.A.at, p.omega.at]).toEqual([1 / 3, 2 / 3]);
    expect(l.ports.map((q) => q.name)).toEqual(["A", "B", "omega", "com"]);
    expect([l.rows, l.columns]).toEqual([2, 0]);
  });

  it("moves a bonded port to the side of its neighbours, ordered as they are", () => {
    // O1 bonded to something on the left, omega to two things below, O2 and P to the right (P higher)
    const l = placePorts(["O1", "O2", "omega", "P", "com"], { x: 0, y: 0 }, {
      O1: [{ x: -300, y: 50 }],
      O2: [{ x: 300, y: 80 }],
      P: [{ x: 300, y: -80 }],
      omega: [{ x: -200, y: 400 }, { x: 200, y: 420 }],
    });
    const p = byName(l);
    expect(p.O1.side).toBe("left");
    expect(p.omega.side).toBe("bottom");
    expect([p.O2.side, p.P.side]).toEqual(["right", "right"]);
    expect(p.P.at).toBeLessThan(p.O2.at); // the higher neighbour's port is higher: no crossing
    // com has no bond: its home side (index 4: left), after O1
    expect(p.com.side).toBe("left");
    expect(p.com.at).toBeGreaterThan(p.O1.at);
    expect(l.columns).toBe(1);
  });

  it("gives a port's point on the box's border, and an anchor of no size there", () => {
    const box = { cx: 100, cy: 50, width: 80, height: 40 };
    expect(portPoint(box, { side: "left", at: 0.25 })).toEqual({ x: 60, y: 40 });
    expect(portPoint(box, { side: "right", at: 0.5 })).toEqual({ x: 140, y: 50 });
    expect(portPoint(box, { side: "top", at: 0.5 })).toEqual({ x: 100, y: 30 });
    expect(portPoint(box, { side: "bottom", at: 0.75 })).toEqual({ x: 120, y: 70 });
    expect(portAnchor(box, { side: "right", at: 0.5 })).toEqual({ cx: 140, cy: 50, width: 0, height: 0 });
    // with a clearance, a square around the port point: a bond stops at its edge, clear of the marker
    expect(portAnchor(box, { side: "right", at: 0.5 }, 26)).toEqual({ cx: 140, cy: 50, width: 26, height: 26 });
  });
});
