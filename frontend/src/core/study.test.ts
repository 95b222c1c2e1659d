import { describe, expect, it } from "vitest";
import {
  axisProblem,
  axisValues,
  balanceOk,
  balanceText,
  cell,
  cellEdges,
  defaultAxis,
  gridSize,
  IDLE_PROGRESS,
  looksLog,
  progressFraction,
  reduceProgress,
  runsThatRan,
  scaleColour,
  shortNumber,
  sortPowerRows,
  studyParameters,
  valueColour,
  valueRange,
  type StudyProgress,
} from "./study";

describe("study parameters and grids", () => {
  it("offers the numeric parameters with a range", () => {
    const params = studyParameters({
      parameters: {
        KP: { value: 20, unit: "N m/rad", min: 0.5, max: 100 },
        KD: { value: 0.02, min: 0, max: 0.2 },
        thetaA0: { value: 1.05, unit: "rad" },
        expr: { value: "2*KP", min: 0, max: 1 },
        flat: { value: 1, min: 1, max: 1 },
      },
    });
    expect(params.map((p) => p.name)).toEqual(["KP", "KD"]);
    expect(params[0]).toEqual({ name: "KP", value: 20, min: 0.5, max: 100, unit: "N m/rad" });
    expect(params[1].unit).toBe("");
  });

  it("spaces a first axis in log10 when the range spans decades", () => {
    expect(defaultAxis({ name: "KP", value: 20, min: 0.5, max: 100, unit: "" }, 3).spacing).toBe("log");
    expect(defaultAxis({ name: "KD", value: 0.02, min: 0, max: 0.2, unit: "" }).spacing).toBe("linear");
  });

  it("builds the grid as the server does, both ends included", () => {
    expect(axisValues({ start: 1, stop: 3, count: 3, spacing: "linear" })).toEqual([1, 2, 3]);
    expect(axisValues({ start: 5, stop: 9, count: 1, spacing: "linear" })).toEqual([5]);
    expect(axisValues({ start: 1, stop: 2, count: 0, spacing: "linear" })).toEqual([]);
    const log = axisValues({ start: 1, stop: 100, count: 3, spacing: "log" });
    expect(log[0]).toBeCloseTo(1, 12);
    expect(log[1]).toBeCloseTo(10, 12);
    expect(log[2]).toBeCloseTo(100, 12);
    expect(gridSize([{ count: 3 }, { count: 4 }])).toBe(12);
    expect(gridSize([])).toBe(0);
  });

  it("names what is wrong with an axis", () => {
    const ok = { parameter: "KP", start: 1, stop: 2, count: 3, spacing: "linear" as const };
    expect(axisProblem(ok, 0)).toBeNull();
    expect(axisProblem({ ...ok, parameter: "" }, 0)).toMatch(/axis 1.*choose a parameter/);
    expect(axisProblem({ ...ok, count: 0 }, 1)).toMatch(/axis 2 \(KP\).*count/);
    expect(axisProblem({ ...ok, start: Number.NaN }, 0)).toMatch(/numbers/);
    expect(axisProblem({ ...ok, start: 0, spacing: "log" }, 0)).toMatch(/log spacing/);
  });
});

describe("study progress", () => {
  const started: StudyProgress<{ values: number[] }> = { ...IDLE_PROGRESS, id: "s1", status: "queued", total: 3 };

  it("follows the stream to the finished study", () => {
    let p = reduceProgress(started, { type: "progress", id: "s1", status: "running", done: 1, total: 3 });
    expect(p.status).toBe("running");
    expect(progressFraction(p)).toBeCloseTo(1 / 3);
    p = reduceProgress(p, { type: "finished", id: "s1", status: "done", done: 3, total: 3, result: { values: [1, 2, 3] } });
    expect(p.status).toBe("done");
    expect(p.result).toEqual({ values: [1, 2, 3] });
    expect(progressFraction(p)).toBe(1);
  });

  it("never goes back, ignores other studies, and stays finished", () => {
    let p = reduceProgress(started, { id: "s1", status: "running", done: 2, total: 3 });
    p = reduceProgress(p, { id: "s1", status: "running", done: 1, total: 3 }); // a late poll
    expect(p.done).toBe(2);
    expect(reduceProgress(p, { id: "other", status: "done", done: 9, total: 9 })).toBe(p);
    const done = reduceProgress(p, { id: "s1", status: "cancelled", done: 2, total: 3, result: { values: [1] } });
    expect(reduceProgress(done, { id: "s1", status: "running", done: 3 })).toBe(done);
    expect(progressFraction(done)).toBeCloseTo(2 / 3);
  });

  it("counts a cancelled study's runs from its result (dropped runs are not runs)", () => {
    expect(runsThatRan({ status: "cancelled", done: 10 }, { values: [1, null, 2, null, null], failures: [{}] })).toBe(3);
    expect(runsThatRan({ status: "cancelled", done: 2 }, { values: [1, 2, 3] })).toBe(2);
    expect(runsThatRan({ status: "running", done: 4 }, { values: [null] })).toBe(4);
    expect(runsThatRan({ status: "cancelled", done: 4 }, null)).toBe(4);
  });

  it("keeps why a study failed", () => {
    const failed = reduceProgress(started, { id: "s1", status: "failed", done: 3, total: 3, detail: [{ message: "every run fails" }] });
    expect(failed.error).toBe("every run fails");
    const missing = reduceProgress(started, { type: "error", id: "s1", detail: [{ message: "no study s1", hint: "start one" }] });
    expect(missing.status).toBe("failed");
    expect(missing.error).toBe("no study s1 (start one)");
    expect(progressFraction({ done: 0, total: 0, status: "queued" })).toBe(0);
  });
});

describe("heat map", () => {
  it("maps a range onto the colour scale, grey for failed runs", () => {
    expect(scaleColour(0)).toEqual([68, 1, 84]);
    expect(scaleColour(1)).toEqual([253, 231, 37]);
    expect(scaleColour(2)).toEqual([253, 231, 37]);
    expect(scaleColour(-1)).toEqual([68, 1, 84]);
    const mid = scaleColour(0.5);
    expect(mid).toEqual([33, 144, 141]);
    expect(valueColour(5, [0, 10])).toBe("rgb(33, 144, 141)");
    expect(valueColour(null, [0, 10])).toBe("#c8c8c8");
    expect(valueColour(1, null)).toBe("#c8c8c8");
  });

  it("finds the finite range of the values", () => {
    expect(valueRange([3, null, 1, Number.NaN, 2])).toEqual([1, 3]);
    expect(valueRange([null])).toBeNull();
    const flat = valueRange([2, 2])!;
    expect(flat[0]).toBeLessThan(2);
    expect(flat[1]).toBeGreaterThan(2);
  });

  it("reads the row-major grid and the cell edges", () => {
    const values = [1, 2, 3, 4, 5, 6]; // shape [2, 3]
    expect(cell(values, [2, 3], 1, 0)).toBe(4);
    expect(cell(values, [2, 3], 0, 2)).toBe(3);
    expect(cellEdges([1, 2, 4])).toEqual([0.5, 1.5, 3, 5]);
    expect(cellEdges([7])).toEqual([6.5, 7.5]);
    const e = cellEdges([1, 10, 100], true);
    expect(e[0]).toBeCloseTo(10 ** -0.5);
    expect(e[1]).toBeCloseTo(10 ** 0.5);
    expect(looksLog([1, 10, 100])).toBe(true);
    expect(looksLog([1, 2, 3])).toBe(false);
  });
});

describe("numbers and the power view", () => {
  it("shows numbers short", () => {
    expect(shortNumber(20)).toBe("20");
    expect(shortNumber(0.123456)).toBe("0.123");
    expect(shortNumber(2.1e-8)).toBe("2.1e-8");
    expect(shortNumber(null)).toBe("–");
  });

  it("words the balance error and judges it", () => {
    expect(balanceText(2.13e-8)).toBe("balance error 2.1e-8 of the input energy");
    expect(balanceText(0)).toBe("balance error 0 of the input energy");
    expect(balanceText(null)).toMatch(/not defined/);
    expect(balanceOk(2e-8)).toBe(true);
    expect(balanceOk(2e-6)).toBe(false);
    expect(balanceOk(null)).toBe(false);
  });

  it("orders the table by role, then element", () => {
    const rows = [
      { element: "R1", role: "dissipated" },
      { element: "JB", role: "stored" },
      { element: "Se", role: "input" },
      { element: "JA", role: "stored" },
      { element: "N", role: "external" },
    ];
    expect(sortPowerRows(rows).map((r) => r.element)).toEqual(["Se", "N", "JA", "JB", "R1"]);
  });
});
