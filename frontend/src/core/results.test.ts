import { describe, expect, it } from "vitest";
import { defaultPlots, resultToCsv, seriesGroups } from "./results";

const result = { t: [0, 0.5, 1], series: { "JA.p": [0, 1, 2], thetaA: [1, 1.5, 2], "b1.e": [3, 3, 3], "b1.f": [0, 0, 1], "b1.P": [0, 0, 3] } };

describe("results", () => {
  it("writes CSV with t first and one row per time", () => {
    const csv = resultToCsv(result).trim().split("\n");
    expect(csv[0]).toBe("t,JA.p,thetaA,b1.e,b1.f,b1.P");
    expect(csv).toHaveLength(4);
    expect(csv[2]).toBe("0.5,1,1.5,3,0,0");
  });
  it("writes each header with its unit when told them, quoting a unit that holds a comma", () => {
    const units: Record<string, string> = { "JA.p": "N·m·s", thetaA: "rad", "b1.e": 'a,"b' };
    const csv = resultToCsv(result, (n) => (Object.prototype.hasOwnProperty.call(units, n) ? units[n] : null)).split("\n");
    expect(csv[0]).toBe('t [s],JA.p [N·m·s],thetaA [rad],"b1.e [a,""b]",b1.f,b1.P');
    expect(csv[1]).toBe("0,0,1,3,0,0");
  });
  it("groups signals by kind", () => {
    expect(seriesGroups(Object.keys(result.series))).toEqual([
      ["observers and outputs", ["thetaA"]],
      ["states", ["JA.p"]],
      ["efforts", ["b1.e"]],
      ["flows", ["b1.f"]],
      ["powers", ["b1.P"]],
    ]);
  });
  it("plots named signals by default, else states", () => {
    expect(defaultPlots(result)).toEqual([{ title: "Signals", signals: ["thetaA"] }]);
    expect(defaultPlots({ t: [0], series: { "C1.q": [0] } })).toEqual([{ title: "States", signals: ["C1.q"] }]);
  });
});

import { plottedSeries } from "./results";
describe("plottedSeries", () => {
  it("asks for the plotted signals that exist, once each; null when it cannot tell", () => {
    const plots = [{ title: "a", signals: ["F1", "F2"] }, { title: "b", signals: ["F1", "gone"] }];
    expect(plottedSeries(plots, ["F1", "F2", "x"])).toEqual(["F1", "F2"]);
    expect(plottedSeries([], ["F1"])).toBeNull();
    expect(plottedSeries(plots, [])).toBeNull();
  });
});

import { resultKey } from "./results";
import { emptyDocument } from "./document";
describe("resultKey", () => {
  it("changes with the model, not with the layout or the plots", () => {
    const doc = emptyDocument();
    expect(resultKey({ ...doc, layout: { elements: { a: { x: 1, y: 2 } } }, plots: [{ title: "x", signals: [] }] })).toBe(resultKey(doc));
    expect(resultKey({ ...doc, parameters: { K: { value: 2 } } })).not.toBe(resultKey(doc));
    expect(resultKey({ ...doc, simulation: { ...doc.simulation, t_end: 3 } })).not.toBe(resultKey(doc));
  });
});
