import { describe, expect, it } from "vitest";
import { acyclic, columnsOf, crossings, layeredLayout, type LayoutEdge, type LayoutNode } from "./layout";

const nodes = (ids: string[], width = 60, height = 40): LayoutNode[] => ids.map((id) => ({ id, width, height }));
const edges = (pairs: string): LayoutEdge[] =>
  pairs.split(" ").map((p) => {
    const [from, to] = p.split(">");
    return { from, to };
  });

/** Whether two boxes (top-left + size) overlap. */
function overlap(a: { x: number; y: number }, b: { x: number; y: number }, n: LayoutNode, m: LayoutNode): boolean {
  return a.x < b.x + m.width && b.x < a.x + n.width && a.y < b.y + m.height && b.y < a.y + n.height;
}

describe("layered layout", () => {
  it("puts a chain from left to right, level", () => {
    const l = layeredLayout(nodes(["a", "b", "c"]), edges("a>b b>c"));
    expect(l.columns).toEqual({ a: 0, b: 1, c: 2 });
    expect(l.positions.a.x).toBeLessThan(l.positions.b.x);
    expect(l.positions.b.x).toBeLessThan(l.positions.c.x);
    expect(new Set(Object.values(l.positions).map((p) => p.y)).size).toBe(1);
  });

  it("breaks a cycle and still lays out every node", () => {
    const dag = acyclic(["a", "b", "c"], edges("a>b b>c c>a"));
    expect(dag).toEqual(edges("a>b b>c a>c")); // the closing edge reversed
    const l = layeredLayout(nodes(["a", "b", "c"]), edges("a>b b>c c>a"));
    expect(Object.keys(l.positions).sort()).toEqual(["a", "b", "c"]);
    expect(l.columns).toEqual({ a: 0, b: 1, c: 2 });
  });

  it("pulls a source next to what it feeds", () => {
    expect(columnsOf(["a", "b", "c", "s"], edges("a>b b>c s>c"))).toEqual({ a: 0, b: 1, c: 2, s: 1 });
  });

  it("orders columns to undo the crossings of the input order", () => {
    // input order puts x above y in column 1 while their sources are the other way round
    const ns = nodes(["p", "q", "y", "x"]);
    const es = edges("p>x q>y");
    const naive = crossings([["p", "q"], ["y", "x"]], es, { p: 0, q: 0, x: 1, y: 1 });
    expect(naive).toBe(1);
    const l = layeredLayout(ns, es);
    const above = (u: string, v: string) => l.positions[u].y < l.positions[v].y;
    expect(above("p", "q")).toBe(above("x", "y"));
  });

  it("never overlaps two nodes, and is the same every time", () => {
    const ids = ["s", "a", "b", "c", "d", "e", "f", "t"];
    const ns = ids.map((id, i) => ({ id, width: 40 + 10 * i, height: 30 + (i % 3) * 8 }));
    const es = edges("s>a s>b s>c a>d b>d c>e d>f e>f f>t s>t");
    const l = layeredLayout(ns, es);
    for (const n of ns) for (const m of ns) if (n !== m) expect(overlap(l.positions[n.id], l.positions[m.id], n, m), `${n.id} ${m.id}`).toBe(false);
    expect(layeredLayout(ns, es)).toEqual(l);
    expect(Math.min(...Object.values(l.positions).map((p) => p.y))).toBe(0);
  });

  it("bends a long edge around the nodes of the columns between its ends", () => {
    // a feeds m (next column) and z two columns on; the edge a>z bends once, beside m
    const ns = nodes(["a", "m", "z", "k"]);
    const es = edges("a>m m>z a>z k>m");
    const l = layeredLayout(ns, es);
    expect(l.bends[0]).toEqual([]);
    expect(l.bends[2]).toHaveLength(1);
    const bend = l.bends[2][0];
    const m = l.positions.m;
    expect(bend.x).toBe(m.x + 30); // the middle column's centre
    expect(bend.y < m.y || bend.y > m.y + 40).toBe(true); // not through m
  });

  it("keeps the columns it is given", () => {
    const l = layeredLayout(nodes(["a", "b"]), edges("a>b"), { columns: { a: 0, b: 3 } });
    expect(l.columns).toEqual({ a: 0, b: 3 });
    expect(l.bends[0]).toHaveLength(2);
  });
});
