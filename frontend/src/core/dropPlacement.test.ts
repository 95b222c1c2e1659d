import { describe, expect, it } from "vitest";
import { freeSpot, type PlacedBox } from "./layout";

const box = (x: number, y: number, width = 60, height = 30): PlacedBox => ({ x, y, width, height });
const overlap = (a: PlacedBox, b: PlacedBox) => a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;

describe("freeSpot: where a dropped element goes", () => {
  it("keeps the drop point when nothing is there", () => {
    expect(freeSpot(box(100, 100), [box(300, 300)], 20)).toEqual({ x: 100, y: 100 });
  });

  it("moves a drop on another element to the nearest free grid point beside it", () => {
    const taken = [box(100, 100)];
    const at = freeSpot(box(100, 100), taken, 20, 10);
    const placed = box(at.x, at.y);
    expect(overlap(placed, taken[0])).toBe(false);
    // the nearest: straight above (30 tall + 10 gap = 40 up), not further
    expect(at).toEqual({ x: 100, y: 60 });
    expect((at.x - 100) % 20).toBe(0);
  });

  it("finds room among many boxes and never lands on one", () => {
    const taken: PlacedBox[] = [];
    for (let i = 0; i < 5; i++) for (let j = 0; j < 5; j++) taken.push(box(i * 70, j * 40));
    const at = freeSpot(box(140, 80), taken, 10, 0);
    const placed = box(at.x, at.y);
    expect(taken.filter((t) => overlap(placed, t))).toHaveLength(0);
    // it is the closest such point: every point of the grid nearer is taken
    const d = Math.hypot(at.x - 140, at.y - 80);
    for (let dx = -20; dx <= 20; dx++)
      for (let dy = -20; dy <= 20; dy++) {
        if (Math.hypot(dx * 10, dy * 10) >= d) continue;
        const b = box(140 + dx * 10, 80 + dy * 10);
        expect(taken.some((t) => overlap(b, t))).toBe(true);
      }
  });

  it("gives the drop point back when no room is within reach", () => {
    expect(freeSpot(box(0, 0), [box(-1000, -1000, 3000, 3000)], 20, 0, 3)).toEqual({ x: 0, y: 0 });
  });
});
