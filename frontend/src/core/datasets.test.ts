import { describe, expect, it } from "vitest";
import { alignOverlay, datasetsOf, datasetSummary, defaultTimeColumn, deleteDataset, formProblem, headerColumns, interpolateAt, measuredSeries, measuredSignals, nameFromFile, parseRequest, residual, rms, setDataset, type Dataset } from "./datasets";
import { emptyDocument } from "./document";
import { CommandError } from "./errors";
import { PROTOTYPE_NAMES } from "./keys";

const SET: Dataset = { source: "run.csv", time: [0, 0.5, 1], columns: { x: { unit: "m", values: [0, 1, 4] }, F: { unit: "N", values: [2, 2, 2] } } };

describe("reading a file's header", () => {
  it("finds the columns and their units whatever the separator", () => {
    expect(headerColumns("time [ms], tau [N m]\n0, 0\n")).toEqual([{ name: "time", unit: "ms" }, { name: "tau", unit: "N m" }]);
    expect(headerColumns("\n# a note\nt;angle (rad)\n0;0,1\n")).toEqual([{ name: "t", unit: "" }, { name: "angle", unit: "rad" }]);
    expect(headerColumns('"s"\t"x [m]"\n')).toEqual([{ name: "s", unit: "" }, { name: "x", unit: "m" }]);
    expect(headerColumns("")).toEqual([]);
  });

  it("takes time or t as the time column, else the first, as the server does", () => {
    expect(defaultTimeColumn(headerColumns("x, T, y"))).toBe("T");
    expect(defaultTimeColumn(headerColumns("sec, x"))).toBe("sec");
    expect(defaultTimeColumn([])).toBe("");
  });

  it("asks the parse endpoint for the chosen time column and only the units typed", () => {
    const units = new Map([["x", " mm "], ["F", ""], ["__proto__", "kg"]]);
    const body = parseRequest({ csv: "t,x\n0,1\n", name: " run ", time: "t", units, source: "a.csv", interpolation: "hold", outside: "zero" });
    expect(body).toMatchObject({ csv: "t,x\n0,1\n", name: "run", time: "t", source: "a.csv", interpolation: "hold", outside: "zero" });
    // A column named __proto__ is a key like any other (the record has no prototype).
    expect(Object.entries(body.units ?? {})).toEqual([["x", "mm"], ["__proto__", "kg"]]);
    expect(JSON.parse(JSON.stringify(body)).units).toEqual(JSON.parse('{"x":"mm","__proto__":"kg"}'));
    const bare = parseRequest({ csv: "a", name: "d", time: "", units: new Map(), source: "", interpolation: "linear", outside: "hold" });
    expect("time" in bare || "units" in bare).toBe(false);
  });

  it("names a data set after its file and says what the form lacks", () => {
    expect(nameFromFile("run 2 (k=150).csv")).toBe("run_2__k_150_");
    expect(nameFromFile("2024.csv")).toBe("data");
    expect(formProblem({ csv: "", name: "d" })).toMatch(/choose a CSV/);
    expect(formProblem({ csv: "t,x", name: "2d" })).toMatch(/^name:/);
    expect(formProblem({ csv: "t,x", name: "d" })).toBeNull();
  });
});

describe("the document's data sets", () => {
  it("adds, replaces and removes datasets[NAME], leaving the document given untouched", () => {
    const doc = emptyDocument();
    const one = setDataset(doc, "run", SET);
    expect(doc.datasets).toBeUndefined();
    expect([...datasetsOf(one).keys()]).toEqual(["run"]);
    const two = setDataset(one, "run", { ...SET, source: "again.csv" });
    expect(datasetsOf(two).get("run")?.source).toBe("again.csv");
    expect(datasetsOf(deleteDataset(two, "run")).size).toBe(0);
    expect(deleteDataset(two, "other")).toBe(two);
  });

  it("refuses a name that is not an identifier or is someone else's", () => {
    const doc = { ...emptyDocument(), parameters: { k: { value: 1 } } };
    expect(() => setDataset(doc, "k", SET)).toThrow(CommandError);
    expect(() => setDataset(doc, "a.b", SET)).toThrow(/not a usable/);
  });

  it("keeps data sets named like Object.prototype apart", () => {
    let doc = emptyDocument();
    for (const n of PROTOTYPE_NAMES.filter((n) => /^[A-Za-z_]\w*$/.test(n))) doc = setDataset(doc, n, SET);
    expect(measuredSignals(doc)).toHaveLength(2 * PROTOTYPE_NAMES.filter((n) => /^[A-Za-z_]\w*$/.test(n)).length);
    expect(measuredSeries(datasetsOf(doc), "__proto__.x")?.values).toEqual([0, 1, 4]);
    expect(measuredSeries(datasetsOf(doc), "constructor.toString")).toBeUndefined();
    expect(measuredSeries(datasetsOf(emptyDocument()), "constructor.x")).toBeUndefined();
  });

  it("lists each column as NAME.COLUMN and summarises a data set", () => {
    const doc = setDataset(emptyDocument(), "run", SET);
    expect(measuredSignals(doc)).toEqual(["run.x", "run.F"]);
    expect(measuredSeries(datasetsOf(doc), "run.x")).toEqual({ signal: "run.x", dataset: "run", column: "x", t: [0, 0.5, 1], values: [0, 1, 4], unit: "m" });
    expect(measuredSeries(datasetsOf(doc), "run")).toBeUndefined();
    expect(datasetSummary(SET)).toBe("3 rows · t = 0…1 s · x [m], F [N]");
  });
});

describe("the overlay on one time axis", () => {
  it("merges the result's times with the data's, each series at its own times", () => {
    const data = alignOverlay([0, 1, 2], [[10, 11, 12], [0, -1, -2]], [{ t: [0.5, 1, 3], values: [7, 8, 9] }]);
    expect(data[0]).toEqual([0, 0.5, 1, 2, 3]);
    expect(data[1]).toEqual([10, null, 11, 12, null]);
    expect(data[2]).toEqual([0, null, -1, -2, null]);
    expect(data[3]).toEqual([null, 7, 8, null, 9]);
  });

  it("puts two data sets' columns on the same axis", () => {
    const data = alignOverlay([0, 2], [], [{ t: [1], values: [5] }, { t: [1, 1.5], values: [6, 7] }]);
    expect(data).toEqual([[0, 1, 1.5, 2], [null, 5, null, null], [null, 6, 7, null]]);
  });
});

describe("the residual", () => {
  it("reads a series by straight lines between its samples, null outside", () => {
    const t = [0, 1, 3];
    const y = [0, 2, 6];
    expect(interpolateAt(t, y, 0)).toBe(0);
    expect(interpolateAt(t, y, 0.25)).toBeCloseTo(0.5, 15);
    expect(interpolateAt(t, y, 2)).toBeCloseTo(4, 15);
    expect(interpolateAt(t, y, 3)).toBe(6);
    expect(interpolateAt(t, y, -0.1)).toBeNull();
    expect(interpolateAt(t, y, 3.1)).toBeNull();
    expect(interpolateAt([0, 1], [0, null], 0.5)).toBeNull();
  });

  it("is the simulated series at the measured times minus the measurement", () => {
    // A sine sampled finely, measured at uneven times with a known offset: the residual is the
    // offset to the interpolation's own error, h^2/8 max|y''| = (1e-3)^2 / 8.
    const t = Array.from({ length: 3001 }, (_, i) => i * 1e-3);
    const y = t.map(Math.sin);
    const mt = [0.1234, 0.777, 1.5, 2.9999, 3.5];
    const r = residual(t, y, { t: mt, values: mt.map((x) => Math.sin(x) - 0.25) });
    for (const v of r.slice(0, 4)) expect(Math.abs((v ?? NaN) - 0.25)).toBeLessThan(1.3e-7);
    expect(r[4]).toBeNull(); // past the run's end
    expect(rms([3, null, -4])).toBeCloseTo(Math.sqrt(12.5), 14);
    expect(rms([null])).toBeNull();
  });
});
