import { describe, expect, it } from "vitest";
import { readDocument } from "./convert";
import type { ModelDocument } from "./document";
import { PROTOTYPE_NAMES } from "./keys";
import {
  bandSeries,
  defaultDistribution,
  defaultOutput,
  distributionIn,
  distributionProblem,
  failureSummary,
  keepChosen,
  monteCarloProblems,
  monteCarloRequest,
  numericParameters,
  onGrid,
  outputChoices,
  parameterColour,
  rankingRows,
  sensitivityCurves,
  sensitivityProblems,
  sensitivityRequest,
  toggled,
  type BandResult,
  type SensitivityAnswer,
} from "./sensitivity";

/** An RC charge, V (1 - exp(-t / (R C))), with an expression parameter that no form may vary. */
function rc(): ModelDocument {
  return readDocument({
    format: "bondstudio-model",
    version: 1,
    name: "RC",
    parameters: { V: { value: 2, unit: "V" }, R: { value: 1000, unit: "Ohm", min: 10, max: 1e5 }, C: { value: 1e-3, unit: "F" }, tau: { value: "R*C" } },
    elements: [
      { id: "Src", type: "Se", parameters: { effort: "V" } },
      { id: "J", type: "1" },
      { id: "Res", type: "R", parameters: { resistance: "R" } },
      { id: "Cap", type: "C", parameters: { capacitance: "C" }, initial: 0 },
    ],
    bonds: [
      { id: "b1", from: "Src", to: "J" },
      { id: "b2", from: "J", to: "Res" },
      { id: "b3", from: "J", to: "Cap" },
    ],
    observers: [],
    outputs: { vC: { expression: "Cap.e", unit: "V" } },
    simulation: { t_end: 5, points: 6 },
  });
}

const T = [0, 1, 2, 3, 4, 5];
const TAU = 1;

/**
 * The RC's answer worked out by hand: y = V (1 - e^(-t/tau)), so (V / y) dy/dV = 1 and
 * (R / y) dy/dR = -(t/tau) e^(-t/tau) / (1 - e^(-t/tau)); at t = 0 y is 0 and the server gives null.
 */
function rcAnswer(): SensitivityAnswer {
  const sR = T.map((t) => (t === 0 ? null : (-(t / TAU) * Math.exp(-t / TAU)) / (1 - Math.exp(-t / TAU))));
  return {
    t: T,
    outputs: ["vC"],
    parameters: ["V", "R"],
    values: { V: 2, R: 1000 },
    normalised: { vC: { V: T.map((t) => (t === 0 ? null : 1)), R: sR } },
    ranking: {
      vC: [
        { parameter: "V", score: 0.8, peak: 1, peak_t: 1 },
        { parameter: "R", score: 0.2, peak: Math.abs(sR[1]!), peak_t: 1 },
      ],
    },
    notes: [],
    runs: 5,
  };
}

describe("what the forms offer", () => {
  it("offers the parameters given as numbers, not expressions, with their units and ranges", () => {
    const ps = numericParameters(rc());
    expect(ps.map((p) => p.name)).toEqual(["V", "R", "C"]);
    expect(ps[1]).toEqual({ name: "R", value: 1000, unit: "Ohm", min: 10, max: 1e5 });
    expect(ps[0].min).toBeNull();
  });

  it("offers the result's series, else the document's named signals; the default output is a named one", () => {
    const doc = rc();
    expect(outputChoices(doc, [])).toEqual(["vC"]);
    const series = ["Cap.q", "b1.e", "b1.f", "vC"];
    expect(outputChoices(doc, series)).toEqual(series);
    expect(defaultOutput(doc, series)).toBe("vC");
    expect(defaultOutput({ observers: [], outputs: {} }, series)).toBe("Cap.q");
    expect(defaultOutput(doc, [])).toBeNull();
  });

  it("keeps only the chosen names still offered, and toggles one without moving the rest", () => {
    expect(keepChosen(["R", "gone", "V"], ["V", "R", "C"])).toEqual(["R", "V"]);
    expect(toggled(["V", "R"], "C", true)).toEqual(["V", "R", "C"]);
    expect(toggled(["V", "R", "C"], "R", false)).toEqual(["V", "C"]);
    expect(toggled(["V"], "V", true)).toEqual(["V"]);
  });
});

describe("sensitivity requests", () => {
  it("send the document as it is (a slider's value included), the outputs, parameters, step and run id", () => {
    const doc = rc();
    doc.parameters.R = { ...doc.parameters.R, value: 2500 }; // a slider pulled
    const body = sensitivityRequest(doc, { outputs: ["vC"], vary: ["R", "V"], step: 1e-3 }, "a".repeat(32));
    expect(body.model.parameters.R.value).toBe(2500);
    expect(body).toMatchObject({ outputs: ["vC"], vary: ["R", "V"], step: 1e-3, run: "a".repeat(32) });
    expect("run" in sensitivityRequest(doc, { outputs: ["vC"], vary: ["R"], step: 1e-3 })).toBe(false);
  });

  it("name each field that keeps the form from running", () => {
    expect(sensitivityProblems({ outputs: ["vC"], vary: ["R"], step: 1e-3 })).toEqual([]);
    const bad = sensitivityProblems({ outputs: [], vary: [], step: 0.5 });
    expect(bad.map((p) => p.split(":")[0])).toEqual(["outputs", "parameters", "step"]);
    expect(sensitivityProblems({ outputs: ["vC"], vary: Array.from({ length: 25 }, (_, i) => `p${i}`), step: 1e-3 })[0]).toMatch(/^parameters: at most 24/);
  });
});

describe("the ranking table and the curves", () => {
  it("rank as the server ranked, bars as shares of the top score, colours by the answer's parameter order", () => {
    const rows = rankingRows(rcAnswer(), "vC");
    expect(rows.map((r) => [r.rank, r.parameter])).toEqual([
      [1, "V"],
      [2, "R"],
    ]);
    expect(rows[0].share).toBe(1);
    expect(rows[1].share).toBeCloseTo(0.25, 12);
    // The peak of |S_R| is at the first time y is not 0: t e^-t / (1 - e^-t) at t = 1.
    expect(rows[1].peak).toBeCloseTo(1 / (Math.E - 1), 12);
    expect(rows[1].peakT).toBe(1);
    expect(rows.map((r) => r.colour)).toEqual([parameterColour(0), parameterColour(1)]);
    expect(rankingRows(rcAnswer(), "not an output")).toEqual([]);
  });

  it("keep a gap where the sensitivity is not given, the curves in the answer's parameter order", () => {
    const c = sensitivityCurves(rcAnswer(), "vC");
    expect(c.labels).toEqual(["V", "R"]);
    expect(c.data[0]).toEqual(T);
    expect(c.data[1]).toEqual([null, 1, 1, 1, 1, 1]);
    expect(c.data[2][0]).toBeNull();
    expect(c.data[2][3]).toBeCloseTo(-3 * Math.exp(-3) / (1 - Math.exp(-3)), 12);
    expect(c.colours).toEqual([parameterColour(0), parameterColour(1)]);
  });

  it("read hostile parameter and output names as data, never as an object's own keys", () => {
    const names = [...PROTOTYPE_NAMES];
    const a: SensitivityAnswer = {
      t: [0, 1],
      outputs: ["constructor"],
      parameters: names,
      values: Object.fromEntries(names.map((n) => [n, 1])),
      normalised: Object.fromEntries([["constructor", Object.fromEntries(names.map((n, i) => [n, [i, -i]]))]]),
      ranking: Object.fromEntries([["constructor", names.map((n, i) => ({ parameter: n, score: names.length - i, peak: i, peak_t: 1 }))]]),
      notes: [],
      runs: 1 + 2 * names.length,
    };
    const rows = rankingRows(a, "constructor");
    expect(rows.map((r) => r.parameter)).toEqual(names);
    expect(rows.map((r) => r.colour)).toEqual(names.map((_, i) => parameterColour(i)));
    const c = sensitivityCurves(a, "constructor");
    expect(c.labels).toEqual(names);
    expect(c.data.slice(1)).toEqual(names.map((_, i) => [i, -i]));
    // An output that is a prototype name but not in the answer has nothing.
    expect(rankingRows(a, "toString")).toEqual([]);
    expect(sensitivityCurves(a, "__proto__").labels).toEqual([]);
  });
});

describe("Monte Carlo requests", () => {
  it("turn ± per cent into a std of the parameter's current value, and send a uniform's bounds", () => {
    const doc = rc();
    doc.parameters.R = { ...doc.parameters.R, value: 2000 }; // a slider pulled: the mean and the per cent follow it
    const params = numericParameters(doc);
    const [V, R] = params;
    const dR = { ...defaultDistribution(R), percent: 5 };
    const dV = { ...defaultDistribution(V), kind: "uniform" as const, min: 1.5, max: 2.5 };
    const body = monteCarloRequest(doc, { distributions: [dR, dV], outputs: ["vC"], samples: 20, seed: 7 }, params);
    expect(body.distributions).toEqual([
      { parameter: "R", kind: "normal", std: 100 },
      { parameter: "V", kind: "uniform", min: 1.5, max: 2.5 },
    ]);
    expect(body).toMatchObject({ outputs: ["vC"], samples: 20, seed: 7 });
    expect(body.model.parameters.R.value).toBe(2000);
    expect(distributionIn({ ...dR, spread: "std", std: 42 }, 2000)).toEqual({ parameter: "R", kind: "normal", std: 42 });
  });

  it("name the distribution and field that is wrong", () => {
    const V = numericParameters(rc())[0];
    const d = defaultDistribution(V);
    expect(distributionProblem(d, 2)).toBeNull();
    expect(distributionProblem({ ...d, percent: 0 }, 2)).toMatch(/^distribution of V: the ± per cent/);
    expect(distributionProblem(d, 0)).toMatch(/value of 0/);
    expect(distributionProblem({ ...d, spread: "std", std: -1 }, 2)).toMatch(/standard deviation/);
    expect(distributionProblem({ ...d, kind: "uniform", min: 3, max: 1 }, 2)).toMatch(/min must be below max/);
    expect(distributionProblem(d, undefined)).toMatch(/no numeric parameter/);
    const params = numericParameters(rc());
    expect(monteCarloProblems({ distributions: [], outputs: [], samples: 0, seed: -1 }, params).map((p) => p.split(":")[0])).toEqual(["distributions", "outputs", "samples", "seed"]);
    expect(monteCarloProblems({ distributions: [d], outputs: ["vC"], samples: 100, seed: 0 }, params)).toEqual([]);
  });
});

describe("the band", () => {
  // The RC with V drawn uniformly: the charge is linear in V, so each quantile is V's quantile times the curve.
  const shape = T.map((t) => 1 - Math.exp(-t));
  const result: BandResult = {
    t: T,
    mean: { vC: shape.map((s) => 2 * s) },
    quantiles: { vC: { p5: shape.map((s) => 1.55 * s), p50: shape.map((s) => 2 * s), p95: shape.map((s) => 2.45 * s) } },
    failures: [],
    runs: 20,
  };

  it("is t, the 95 % and 5 % edges, the mean, and the nominal run read on the band's times", () => {
    const nominalT = [0, 0.5, 1.5, 2.5, 3.5, 4.5, 5];
    const b = bandSeries(result, "vC", { t: nominalT, y: nominalT.map((t) => 2 * t) });
    expect(b.hasNominal).toBe(true);
    expect(b.data.length).toBe(5);
    expect(b.data[1]).toEqual(shape.map((s) => 2.45 * s));
    expect(b.data[2]).toEqual(shape.map((s) => 1.55 * s));
    expect(b.data[3]).toEqual(shape.map((s) => 2 * s));
    // A line read linearly between its samples is the line itself.
    (b.data[4] as number[]).forEach((v, i) => expect(v).toBeCloseTo(2 * T[i], 12));
    expect(bandSeries(result, "vC").data.length).toBe(4);
    expect(bandSeries(result, "__proto__").data.slice(1)).toEqual([T.map(() => null), T.map(() => null), T.map(() => null)]);
  });

  it("reads a series on other times: linear between samples, null outside them and across a gap", () => {
    expect(onGrid([0, 0.25, 1, 2], [0, 1], [0, 4])).toEqual([0, 1, 4, null]);
    expect(onGrid([0.5, 1, 1.5], [0, 1, 2], [0, null, 2])).toEqual([null, null, null]);
    expect(onGrid([-1, 0], [0, 1], [3, 5])).toEqual([null, 3]);
  });

  it("counts failures by their message, most frequent first", () => {
    const fail = (message: string) => ({ parameters: { R: -1 }, diagnostics: [{ code: "run-failed", message }] });
    expect(failureSummary([fail("R must be positive"), fail("the step size became too small"), fail("R must be positive"), {}])).toEqual([
      { message: "R must be positive", count: 2 },
      { message: "the run failed", count: 1 },
      { message: "the step size became too small", count: 1 },
    ]);
  });
});
