import { describe, expect, it } from "vitest";
import { emptyDocument, type ModelDocument } from "./document";
import { acceptFit, correlationColour, costPlotGeometry, fitParameterRows, fitProblems, fitRequest, IDLE_FIT, reduceFit, withStd, type FitForm, type FitProgress } from "./fit";

const DOC: ModelDocument = {
  ...emptyDocument("msd"),
  parameters: { m: { value: 1, unit: "kg" }, k: { value: 100, unit: "N/m", min: 1, max: 1000 }, b: { value: 2, min: 0, max: 50 }, g: { value: "9.81" } },
};

function form(): FitForm {
  const parameters = fitParameterRows(DOC).map((p) => (p.name === "k" ? { ...p, on: true, start: 50 } : p));
  return { dataset: "run", parameters, matches: [{ series: "K.q", column: "x", weight: 2 }], t0: 0.1, t1: null, maxEvaluations: 120.4 };
}

describe("the fit's form", () => {
  it("offers each numeric parameter with bounds from its range, else a decade either side", () => {
    const rows = fitParameterRows(DOC);
    expect(rows.map((r) => r.name)).toEqual(["m", "k", "b"]); // g is an expression
    expect(rows[0]).toMatchObject({ min: 0.1, max: 10, start: 1, log: true, on: false, unit: "kg" });
    expect(rows[1]).toMatchObject({ min: 1, max: 1000, start: 100, log: true });
    expect(rows[2]).toMatchObject({ min: 0, max: 50, start: 2, log: false });
    expect(fitParameterRows({ parameters: { z: { value: -3 } } })[0]).toMatchObject({ min: -4, max: -2, log: false });
  });

  it("builds the request from what is ticked, the matches, the window and the budget", () => {
    expect(fitRequest(DOC, form())).toEqual({
      model: DOC,
      data: { dataset: "run" },
      fit: [{ parameter: "k", min: 1, max: 1000, start: 50, log: true }],
      match: [{ series: "K.q", column: "x", weight: 2 }],
      window: { t0: 0.1 },
      settings: { max_evaluations: 120 },
    });
  });

  it("names what is wrong before asking the server", () => {
    expect(fitProblems(form(), ["x"], ["K.q"])).toEqual([]);
    const bad: FitForm = { ...form(), matches: [{ series: "nope", column: "y", weight: 0 }], t0: 1, t1: 0.5 };
    bad.parameters = bad.parameters.map((p) => (p.name === "b" ? { ...p, on: true, log: true, start: 60 } : p));
    expect(fitProblems(bad, ["x"], ["K.q"])).toEqual([
      "b: the start must lie within min and max",
      "b: a log scale needs min > 0",
      "match 1: choose a simulated series",
      "match 1: choose a column of run",
      "match 1: the weight must be above 0",
      "window: its end must be after its start",
    ]);
    expect(fitProblems({ ...form(), dataset: "", parameters: [], matches: [] }, [], [])).toEqual([
      "data: add a data set in the Data tab first",
      "parameters: tick at least one parameter to fit",
      "matches: match at least one series to a measured column",
    ]);
  });
});

describe("the fit's progress", () => {
  it("keeps the cost of each new iteration, ignores other fits and stays finished", () => {
    let s: FitProgress = { ...IDLE_FIT, id: "a", status: "queued" };
    s = reduceFit(s, { type: "progress", id: "a", status: "running", iteration: 1, cost: 10, evaluations: 3 });
    s = reduceFit(s, { type: "progress", id: "a", status: "running", iteration: 2, cost: 1, evaluations: 5 });
    s = reduceFit(s, { id: "a", status: "running", iteration: 1, cost: 10, evaluations: 3 }); // a late poll
    s = reduceFit(s, { type: "progress", id: "b", status: "running", iteration: 9, cost: 0.5 });
    expect(s.costs).toEqual([[1, 10], [2, 1]]);
    expect([s.iteration, s.evaluations]).toEqual([2, 5]);
    const result = { parameters: { k: 150 } } as never;
    s = reduceFit(s, { type: "finished", id: "a", status: "done", iteration: 3, cost: 1e-9, evaluations: 8, result });
    expect(s.status).toBe("done");
    expect(s.result).toBe(result);
    expect(s.costs.at(-1)).toEqual([3, 1e-9]);
    expect(reduceFit(s, { id: "a", status: "running", iteration: 4 })).toBe(s);
  });

  it("tells a failure and a missing fit in words", () => {
    const s = { ...IDLE_FIT, id: "a", status: "running" as const };
    expect(reduceFit(s, { type: "finished", id: "a", status: "failed", detail: [{ message: "the run failed", hint: "shorter" }] }).error).toBe("the run failed (shorter)");
    expect(reduceFit(s, { type: "error", detail: [] }).error).toBe("the fit was not found");
  });
});

describe("the fit's result", () => {
  it("colours a correlation by its size, whatever its sign", () => {
    expect(correlationColour(0.9)).toBe(correlationColour(-0.9));
    const alpha = (r: number) => Number(/([\d.]+)\)$/.exec(correlationColour(r))![1]);
    expect(alpha(0)).toBe(0.08);
    expect(alpha(1)).toBe(0.7);
    expect(alpha(0.5)).toBeGreaterThan(alpha(0.2));
    expect(correlationColour(null)).toBe("#e4e4e4");
  });

  it("shows a value to its standard error's two digits", () => {
    expect(withStd(152.34567, 0.41)).toBe("152.35 ± 0.41");
    expect(withStd(152.34567, 12)).toBe("152 ± 12");
    expect(withStd(3, null)).toBe("3 ± –");
  });

  it("writes the fitted values into the parameters, widening a range that does not hold one", () => {
    const out = acceptFit(DOC, { k: 1500, b: 3.5, nope: 1 });
    expect(out.parameters.k).toEqual({ value: 1500, unit: "N/m", min: 1, max: 1500 });
    expect(out.parameters.b).toEqual({ value: 3.5, min: 0, max: 50 });
    expect(Object.keys(out.parameters)).toEqual(["m", "k", "b", "g"]);
    expect(DOC.parameters.k.value).toBe(100);
  });
});

describe("the cost plot", () => {
  it("puts each iteration's cost on a log scale between whole decades", () => {
    const g = costPlotGeometry([[1, 1e-2], [2, 1e-5], [3, 1e-8]], 320, 150);
    // Decades -8..-2 over the plot's 116 px height from y = 8: 1e-2 at the top, 1e-8 at the bottom.
    expect(g.points.map(([x]) => x)).toEqual([52, 52 + 129, 310]);
    expect(g.points.map(([, y]) => y)).toEqual([8, 8 + 58, 124]);
    expect(g.yTicks.map((t) => t.label)).toEqual(["1e-2", "1e-4", "1e-6", "1e-8"]);
    expect(g.xTicks.map((t) => t.label)).toEqual(["1", "2", "3"]);
  });

  it("draws one point, and leaves out costs a log scale cannot show", () => {
    const g = costPlotGeometry([[4, 0.5], [5, 0], [6, Number.NaN]], 320, 150);
    expect(g.points).toHaveLength(1);
    expect(g.yTicks.map((t) => t.label)).toEqual(["1e0", "1e-1"]);
    expect(costPlotGeometry([], 320, 150).points).toEqual([]);
  });
});
