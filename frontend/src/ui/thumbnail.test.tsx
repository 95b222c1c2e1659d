// @vitest-environment jsdom
/**
 * The Open dialog's small pictures: the shapes of a sketch fit their frame, a damaged sketch gives
 * finite shapes, and the SVG is well-formed with no text of the model (a hostile name is only
 * the picture's accessible label).
 */
import { renderToStaticMarkup } from "react-dom/server";
import { describe, expect, it } from "vitest";
import type { GraphSketch } from "../api/wire";
import { thumbnailShapes } from "../core/thumbnail";
import { MARKUP } from "../test/hostile";
import { Thumbnail } from "./Thumbnail";

const OSCILLATOR: GraphSketch = {
  nodes: [
    { x: 0, y: 0, junction: false },
    { x: 110, y: 0, junction: true },
    { x: 220, y: 0, junction: false },
    { x: 110, y: 110, junction: false },
    { x: 440, y: 220, junction: false },
  ],
  bonds: [
    [0, 1],
    [1, 2],
    [1, 3],
    [1, 4],
  ],
  more: false,
};

function parse(markup: string): Document {
  return new DOMParser().parseFromString(markup, "image/svg+xml");
}

describe("thumbnailShapes", () => {
  it("fits every node into the frame, keeping the graph's proportions", () => {
    const s = thumbnailShapes(OSCILLATOR, 96, 64);
    expect(s.nodes).toHaveLength(5);
    expect(s.bonds).toHaveLength(4);
    for (const n of s.nodes) {
      expect(n.x).toBeGreaterThanOrEqual(0);
      expect(n.x).toBeLessThanOrEqual(96);
      expect(n.y).toBeGreaterThanOrEqual(0);
      expect(n.y).toBeLessThanOrEqual(64);
    }
    // One scale for both axes: elements 0, 2 and 4 are 220 apart in x, 0 and 220 in y.
    const [a, , c, , e] = s.nodes;
    expect(c.x - a.x).toBeCloseTo(e.x - c.x, 5);
    expect(e.y - c.y).toBeCloseTo(c.x - a.x, 5);
    expect(a.y).toBeCloseTo(c.y, 5);
    // A bond runs between its nodes' centres.
    expect(s.bonds[2]).toEqual({ x1: s.nodes[1].x, y1: s.nodes[1].y, x2: s.nodes[3].x, y2: s.nodes[3].y });
    expect(s.nodes.map((n) => n.junction)).toEqual([false, true, false, false, false]);
  });

  it("draws a large graph's marks smaller, never below a readable size", () => {
    const wide: GraphSketch = { nodes: Array.from({ length: 40 }, (_, i) => ({ x: (i % 8) * 110, y: Math.floor(i / 8) * 110, junction: false })), bonds: [], more: false };
    const pair: GraphSketch = { nodes: [OSCILLATOR.nodes[0], OSCILLATOR.nodes[2]], bonds: [[0, 1]], more: false };
    const small = thumbnailShapes(pair).mark;
    const large = thumbnailShapes(wide).mark;
    expect(large.halfWidth).toBeLessThan(small.halfWidth);
    expect(large.halfWidth).toBeGreaterThanOrEqual(2.5);
  });

  it("centres a one-element graph and draws nothing for no sketch", () => {
    const one = thumbnailShapes({ nodes: [{ x: 5000, y: -300, junction: false }], bonds: [], more: false }, 96, 64);
    expect(one.nodes).toEqual([{ x: 48, y: 32, junction: false }]);
    expect(thumbnailShapes(null).nodes).toEqual([]);
    expect(thumbnailShapes(undefined).bonds).toEqual([]);
  });

  it("gives finite shapes for a damaged sketch, dropping bonds to nodes it lacks", () => {
    const bad = {
      nodes: [
        { x: Number.NaN, y: Infinity, junction: "yes" },
        { x: 10, y: 10, junction: true },
      ],
      bonds: [
        [0, 1],
        [0, 7],
        [-1, 0],
        [0.5, 1],
      ],
      more: true,
    } as unknown as GraphSketch;
    const s = thumbnailShapes(bad);
    expect(s.bonds).toHaveLength(1);
    expect(s.more).toBe(true);
    expect(s.nodes[0].junction).toBe(false);
    for (const v of s.nodes.flatMap((n) => [n.x, n.y])) expect(Number.isFinite(v)).toBe(true);
  });
});

describe("Thumbnail", () => {
  it("is a well-formed SVG with one line per bond and one mark per element", () => {
    const doc = parse(renderToStaticMarkup(<Thumbnail sketch={OSCILLATOR} name="Oscillator" />));
    expect(doc.getElementsByTagName("parsererror")).toHaveLength(0);
    const svg = doc.documentElement;
    expect(svg.tagName).toBe("svg");
    expect(svg.getAttribute("viewBox")).toBe("0 0 96 64");
    expect(svg.getElementsByTagName("line")).toHaveLength(4);
    expect(svg.getElementsByTagName("circle")).toHaveLength(1);
    expect(svg.getElementsByTagName("rect")).toHaveLength(1 + 4); // the frame, then the four non-junctions
  });

  it("keeps a hostile name inert: only the label's text, no element or script of it", () => {
    const name = `</svg><script>window.__pwned=1</script>${MARKUP}`;
    const markup = renderToStaticMarkup(<Thumbnail sketch={OSCILLATOR} name={name} />);
    const doc = parse(markup);
    expect(doc.getElementsByTagName("parsererror")).toHaveLength(0);
    for (const tag of ["script", "img", "iframe", "foreignObject"]) expect(doc.getElementsByTagName(tag)).toHaveLength(0);
    expect(doc.documentElement.getAttribute("aria-label")).toBe(`The graph of ${name}`);
    expect(doc.documentElement.textContent).toBe(""); // no text drawn at all
  });

  it("marks a cut graph and an empty one", () => {
    const cut = parse(renderToStaticMarkup(<Thumbnail sketch={{ ...OSCILLATOR, more: true }} name="big" />));
    expect(cut.documentElement.textContent).toBe("…");
    const empty = parse(renderToStaticMarkup(<Thumbnail sketch={null} name="empty" />));
    expect(empty.getElementsByTagName("line")).toHaveLength(1); // a dashed stand-in
    expect(empty.getElementsByTagName("circle")).toHaveLength(0);
  });
});
