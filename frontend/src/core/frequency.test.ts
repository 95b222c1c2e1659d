import { readFileSync } from "node:fs";
import { describe, expect, it } from "vitest";
import { readDocument } from "./convert";
import { emptyDocument } from "./document";
import {
  bodeCurves,
  decibels,
  defaultInput,
  defaultOutput,
  hertz,
  keepChoice,
  modeElements,
  modeRows,
  modeStates,
  niceTicks,
  noteText,
  operatingPoint,
  outputChoices,
  poleZeroBounds,
  radPerSecond,
  responseOf,
  stateElement,
  zeroToRounding,
  type FrequencyMode,
  type Linearization,
} from "./frequency";
import { hostileDocument } from "../test/hostile";

const tube = readDocument(JSON.parse(readFileSync(new URL("../../../models/string_tube_unlike_pretensioned.json", import.meta.url), "utf8")));

describe("units", () => {
  it("reads magnitudes in dB: 20 log10 |G|, none for zero or a gap", () => {
    expect(decibels(1)).toBe(0);
    expect(decibels(10)).toBeCloseTo(20, 12);
    expect(decibels(0.001)).toBeCloseTo(-60, 12);
    expect(decibels(Math.SQRT1_2)).toBeCloseTo(-3.0103, 4);
    expect([decibels(0), decibels(-1), decibels(null), decibels(Number.NaN)]).toEqual([null, null, null, null]);
  });

  it("turns rad/s into Hz and back", () => {
    expect(hertz(2 * Math.PI)).toBeCloseTo(1, 12);
    expect(hertz(100)).toBeCloseTo(15.9155, 4);
    expect(radPerSecond(hertz(537.2))).toBeCloseTo(537.2, 9);
  });
});

describe("defaults", () => {
  it("take the first source as input and the first state (else output) as output", () => {
    expect(defaultInput(tube)).toBe("tauA");
    expect(defaultOutput(tube, ["JA.p", "JP.p"])).toBe("JA.p");
    expect(defaultOutput(tube, [])).toBe("omegaA"); // the first named output
    expect(defaultInput(emptyDocument("e"))).toBeNull();
    expect(defaultOutput(emptyDocument("e"), [])).toBeNull();
    expect(outputChoices(tube, ["JA.p", "F1"])).toEqual(["JA.p", "F1", "omegaA", "omegaP", "P_in", "P_JA", "P_JP", "P_RjA", "P_RjP", "F2", "tau_stop", "P_stop"]);
  });

  it("keep a choice still offered, else fall back", () => {
    expect(keepChoice("F1", ["F1", "F2"], "F2")).toBe("F1");
    expect(keepChoice("gone", ["F1"], "F1")).toBe("F1");
    expect(keepChoice(null, ["F1"], null)).toBeNull();
  });

  it("read a bad operating time as 0", () => {
    expect(operatingPoint("t", 0.5)).toEqual({ t: 0.5 });
    expect(operatingPoint("t", -1)).toEqual({ t: 0 });
    expect(operatingPoint("t", Number.NaN)).toEqual({ t: 0 });
    expect(operatingPoint("equilibrium", 3)).toBe("equilibrium");
  });
});

const stringMode: FrequencyMode = {
  eigenvalue: [-1837.95, 537.2],
  frequency: 1914.8,
  damping: 0.9599,
  shape: { "JA.p": [0.001, 0.002], "JP.p": [-0.001, 0], "Ks1.q": [0.6, -0.1], "Ks2.q": [-0.6, 0.1], thetaA: [0.0001, 0] },
  participation: { "JA.p": 0.02, "JP.p": 0.01, "Ks1.q": 0.49, "Ks2.q": 0.48, thetaA: 0 },
};

describe("the elements of a mode", () => {
  it("reads a state's element: <ELEMENT>.p or .q; an observer has none", () => {
    expect(stateElement("JA.p")).toBe("JA");
    expect(stateElement("Ks1.q")).toBe("Ks1");
    expect(stateElement("__proto__.p")).toBe("__proto__");
    expect(stateElement("thetaA")).toBeNull();
    expect(stateElement("F1.e")).toBeNull();
  });

  it("takes the states with at least a tenth of the largest participation, largest first", () => {
    expect(modeStates(stringMode)).toEqual(["Ks1.q", "Ks2.q"]);
    expect(modeElements(stringMode, tube)).toEqual(["Ks1", "Ks2"]);
    expect(modeElements(stringMode, tube, 0.01)).toEqual(["Ks1", "Ks2", "JA", "JP"]);
  });

  it("reads the shape's moduli when the answer has no participation", () => {
    const { participation: _p, ...bare } = stringMode;
    expect(modeStates(bare)).toEqual(["Ks1.q", "Ks2.q"]);
  });

  it("names only elements of the document, whatever their names", () => {
    const doc = hostileDocument();
    const mode: FrequencyMode = { eigenvalue: [0, 10], frequency: 10, damping: 0, shape: { "__proto__.p": [1, 0], "constructor.q": [0, 0.5], "toString.q": [1, 0] } };
    // toString is a source of this document: no state of it is lit
    expect(modeElements(mode, doc)).toEqual(["__proto__", "constructor"]);
    const modular = { ...tube, elements: [...tube.elements, { id: "link1", type: "module", module: "link" }] };
    expect(modeElements({ ...mode, shape: { "link1.JA.p": [1, 0] } }, modular)).toEqual(["link1"]);
  });

  it("lists each oscillating pair once, then real modes, by frequency", () => {
    const real: FrequencyMode = { eigenvalue: [-9.09, 0], frequency: 9.09, damping: 1, shape: {} };
    const conj: FrequencyMode = { ...stringMode, eigenvalue: [-1837.95, -537.2] };
    expect(modeRows([stringMode, conj, real])).toEqual([real, stringMode]);
  });
});

describe("the Bode curves", () => {
  it("give the closed form of a mass-spring-damper in dB and the phase as sent", () => {
    const [m, k, b] = [1, 100, 2];
    const w = [0.1, 1, 10, 100];
    const mag = w.map((x) => 1 / Math.hypot(k - m * x * x, b * x));
    const phase = w.map((x) => (-Math.atan2(b * x, k - m * x * x) * 180) / Math.PI);
    const [x, db, ph] = bodeCurves(w, { input: "F", output: "x", magnitude: mag, phase, poles: [], zeros: [], gain: 1 });
    expect(x).toEqual(w);
    expect(db[0]).toBeCloseTo(-40, 2); // 1/k
    expect(db[2]).toBeCloseTo(20 * Math.log10(1 / (b * 10)), 9); // at wn: 1/(b wn)
    expect(db[3]).toBeCloseTo(20 * Math.log10(1 / Math.hypot(k - 1e4, 200)), 9);
    expect(ph[2]).toBeCloseTo(-90, 9);
  });

  it("leave gaps where a value is missing", () => {
    const [, db, ph] = bodeCurves([1, 2], { input: "F", output: "x", magnitude: [0, null], phase: [null, 5], poles: [], zeros: [], gain: null });
    expect(db).toEqual([null, null]);
    expect(ph).toEqual([null, 5]);
  });

  it("pick the response of the chosen output to the chosen input", () => {
    const r = (input: string, output: string) => ({ input, output, magnitude: [], phase: [], poles: [], zeros: [], gain: null });
    const answer = { responses: [r("tauA", "JA.p"), r("tauA", "F1")] } as unknown as Linearization;
    expect(responseOf(answer, "tauA", "F1")?.output).toBe("F1");
    expect(responseOf(null, "tauA", "F1")).toBeNull();
  });
});

describe("axes and notes", () => {
  it("choose round ticks", () => {
    expect(niceTicks(0, 10, 5)).toEqual([0, 2, 4, 6, 8, 10]);
    expect(niceTicks(-2000, 100, 4)).toEqual([-2000, -1500, -1000, -500, 0]);
    expect(niceTicks(-0.3, 0.3, 4)).toEqual([-0.2, 0, 0.2]);
  });

  it("frame every pole and the origin", () => {
    const b = poleZeroBounds([[-1838, 537], [-1838, -537], [-9, 0]]);
    expect(b.re[0]).toBeLessThan(-1838);
    expect(b.re[1]).toBeGreaterThan(0);
    expect(b.im[1]).toBeGreaterThan(537);
    expect(b.im[0]).toBe(-b.im[1]);
  });

  it("read a frequency that is zero to rounding as 0", () => {
    expect(zeroToRounding(1.136e-13, 1914.85)).toBe(0);
    expect(zeroToRounding(9.09, 1914.85)).toBe(9.09);
    expect(zeroToRounding(0, 0)).toBe(0);
  });

  it("read a note as text: a string, or a diagnostic's message and hint", () => {
    expect(noteText("strings taut")).toBe("strings taut");
    expect(noteText({ code: "slack", message: "string 1 is slack", hint: "pretension it" })).toBe("string 1 is slack (pretension it)");
    expect(noteText(3)).toBe("3");
  });
});
