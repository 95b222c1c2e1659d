import { describe, expect, it } from "vitest";
import { overlayEdges, overlayNodes } from "../canvas/overlay";
import { toEdges, toNodes } from "../canvas/flowModel";
import { applyFix, clampStep, equationsUsing, figuresOf, playerSteps, hasFixableProblem, stepOverlay, stepView, traceOverlay, type CausalStep } from "./classroom";
import { emptyDocument, type ModelDocument } from "./document";
import { diffDocuments } from "./history";

const STEPS: CausalStep[] = [
  { index: 0, rule: "source", element: "Se1", reason: "Se Se1 imposes effort on bond b1", bonds: [{ bond: "b1", stroke: "to", via: "Se1" }] },
  {
    index: 1,
    rule: "storage-integral",
    element: "I1",
    reason: "I I1 takes integral causality",
    bonds: [
      { bond: "b2", stroke: "to", via: "I1" },
      { bond: "b3", stroke: "from", via: "j1" },
    ],
  },
  { index: 2, rule: "storage-derivative", element: "C1", reason: "C C1 cannot take integral causality", bonds: [{ bond: "b4", stroke: "from", via: "C1" }] },
];

function doc(): ModelDocument {
  const d = emptyDocument("t");
  d.elements = [
    { id: "Se1", type: "Se" },
    { id: "j1", type: "1" },
    { id: "I1", type: "I" },
    { id: "C1", type: "C" },
  ];
  d.bonds = [
    { id: "b1", from: "Se1", to: "j1" },
    { id: "b2", from: "j1", to: "I1" },
    { id: "b3", from: "j1", to: "C1" },
  ];
  d.layout = { elements: { Se1: { x: 0, y: 0 }, j1: { x: 100, y: 0 }, I1: { x: 200, y: 0 }, C1: { x: 100, y: 100 } }, exercise: true };
  return d;
}

describe("step replay", () => {
  it("shows nothing before the first step", () => {
    const v = stepView(STEPS, -1);
    expect(v).toMatchObject({ index: -1, total: 3, step: null, strokes: {}, bonds: [], elements: [] });
  });

  it("accumulates the strokes of the steps so far, highlights the step's own", () => {
    const v = stepView(STEPS, 1);
    expect(v.strokes).toEqual({ b1: "to", b2: "to", b3: "from" });
    expect(v.bonds).toEqual(["b2", "b3"]);
    expect(v.elements).toEqual(["I1", "j1"]);
    expect(v.problem).toBe(false);
    expect(stepView(STEPS, 2).problem).toBe(true);
  });

  it("clamps the index", () => {
    expect(clampStep(9, 3)).toBe(2);
    expect(clampStep(-5, 3)).toBe(-1);
    expect(clampStep(0, 0)).toBe(-1);
    expect(stepView(STEPS, 99).index).toBe(2);
  });

  it("draws only the strokes placed so far on the canvas, the step's bonds in order", () => {
    const d = doc();
    const analysis = { ok: true, causality: { b1: "to", b2: "to", b3: "from" }, diagnostics: [] };
    const overlay = stepOverlay(stepView(STEPS, 0));
    const edges = overlayEdges(toEdges(d, { elements: [], bonds: [] }, analysis), overlay);
    const b1 = edges.find((e) => e.id === "b1")!.data!;
    const b2 = edges.find((e) => e.id === "b2")!.data!;
    expect(b1).toMatchObject({ stroke: "to", highlight: 0, kind: "integral" });
    expect(b2).toMatchObject({ stroke: null, kind: "unknown", dim: true });
    const nodes = overlayNodes(toNodes(d, { elements: [], bonds: [] }, analysis, {}), overlay);
    expect(nodes.find((n) => n.id === "Se1")!.data.highlight).toBe(true);
    expect(nodes.find((n) => n.id === "I1")!.data.highlight).toBe(false);
    expect(overlayEdges(edges, null)).toBe(edges);
  });
});

describe("fixes", () => {
  it("knows which problems have fixes", () => {
    expect(hasFixableProblem({ ok: true, causality: {}, diagnostics: [{ code: "derivative-causality", message: "", severity: "warning" }] })).toBe(true);
    expect(hasFixableProblem({ ok: true, causality: {}, diagnostics: [{ code: "dangling-port", message: "", severity: "warning" }] })).toBe(false);
    expect(hasFixableProblem(null)).toBe(false);
  });

  it("applies a fix as a change of only what it changed, placing the new elements by the split bond", () => {
    const before = doc();
    // The server's answer: the same document with b3 split by a 1-junction J1 carrying R1
    // (and its defaults filled in, which must not count as changes).
    const model = JSON.parse(JSON.stringify(before)) as ModelDocument;
    model.bonds = model.bonds.map((b) => ({ ...b, dimension: 1, from_port: null }));
    model.bonds[2] = { id: "b3", from: "j1", to: "J1" };
    model.bonds.push({ id: "b4", from: "J1", to: "C1" }, { id: "b5", from: "J1", to: "R1" });
    model.elements.push({ id: "J1", type: "1" }, { id: "R1", type: "R", parameters: { resistance: "Rfix1" } });
    model.parameters = { Rfix1: { value: 1, unit: "effort/flow" } };
    delete (model as Partial<ModelDocument>).layout;
    const after = applyFix(before, { model: model as unknown as Record<string, unknown> });
    expect(after.elements.slice(0, 4).every((e, i) => e === before.elements[i])).toBe(true);
    expect(after.bonds[0]).toBe(before.bonds[0]);
    expect(after.layout.exercise).toBe(true);
    expect(after.layout.elements!.J1).toEqual({ x: 100, y: 60 });
    // Across the split bond (vertical), not on top of C1 below.
    expect(after.layout.elements!.R1).toEqual({ x: 20, y: 60 });
    const keys = [...diffDocuments(before, after).keys()].sort();
    expect(keys).toEqual(["bond:b3", "bond:b4", "bond:b5", "element:J1", "element:R1", "parameter:Rfix1", "position:J1", "position:R1"]);
  });
});

describe("equations traced", () => {
  const analysis = {
    ok: true,
    causality: {},
    diagnostics: [],
    equations: [
      { state: "JA.p", latex: "\\dot p = a - b", bonds: ["b1", "b3"], elements: ["JA"], terms: [{ latex: "a", bonds: ["b1"], elements: ["tauA"] }, { latex: "-b", bonds: ["b3"], elements: ["RjA", "wA"] }] },
      { state: "q", latex: "\\dot q = c", bonds: ["b5"], elements: ["C1"], terms: [] },
    ],
  };
  it("lists the equations that use a bond", () => {
    expect(equationsUsing(analysis, "b3").map((e) => e.state)).toEqual(["JA.p"]);
    expect(equationsUsing(analysis, "b5").map((e) => e.state)).toEqual(["q"]);
    expect(equationsUsing(analysis, "b9")).toEqual([]);
    expect(equationsUsing(null, "b1")).toEqual([]);
  });
  it("traces a term to its bonds and elements", () => {
    const o = traceOverlay(analysis.equations[0].terms[1]);
    expect(o).toEqual({ mode: "trace", bonds: ["b3"], elements: ["RjA", "wA"] });
  });
});

describe("library tour", () => {
  it("lists the paper's figures a model's plots reproduce, each once, with its plots", () => {
    const plots = [
      { title: "Angles", signals: [], figure: "Fig. 8" },
      { title: "Velocities", signals: [], figure: "Fig. 8" },
      { title: "Mine", signals: [] },
      { title: "Tensions", signals: [], figure: "Fig. 9" },
    ];
    expect(figuresOf({ plots })).toEqual([
      { figure: "Fig. 8", plots: ["Angles", "Velocities"] },
      { figure: "Fig. 9", plots: ["Tensions"] },
    ]);
    expect(figuresOf({ plots: [] })).toEqual([]);
  });
});

describe("player steps", () => {
  it("end with one step per conflict or derivative causality, naming its culprits", () => {
    const analysis = {
      ok: false,
      causality: { b1: "to" },
      steps: STEPS.slice(0, 1),
      diagnostics: [
        { code: "causal-conflict", message: "bond b2: two efforts imposed on 0-junction j0_1, by Se1 and Se2", severity: "error", elements: ["j0_1", "Se1", "Se2"], bonds: ["b2", "b1"], hint: "put a resistor between them" },
        { code: "dangling-port", message: "x", severity: "warning", elements: ["R1"] },
      ],
    };
    const steps = playerSteps(analysis);
    expect(steps).toHaveLength(2);
    expect(steps[1]).toMatchObject({ index: 1, rule: "conflict", element: "j0_1" });
    expect(steps[1].reason).toBe("Conflict: bond b2: two efforts imposed on 0-junction j0_1, by Se1 and Se2. Put a resistor between them");
    const v = stepView(steps, 1);
    expect(v.problem).toBe(true);
    expect(v.bonds).toEqual(["b2", "b1"]);
    expect(v.elements).toEqual(["j0_1", "Se1", "Se2"]);
    expect(v.strokes).toEqual({ b1: "to" });
    expect(playerSteps(null)).toEqual([]);
  });
});
