import { readFileSync } from "node:fs";
import { describe, expect, it } from "vitest";
import { addElement, deleteItems, deleteModelParameter, moveElements, renameElement, setElementParameter, setModelParameter, setName, setPlots } from "./commands";
import { readDocument } from "./convert";
import type { ModelDocument } from "./document";
import { isLogSlider, isTuning, resetTuning, SLIDER_STEPS, sliderPosition, sliderValue, tunedParameters } from "./tuning";
import { library } from "../test/fixtures";

const shared = readDocument(JSON.parse(readFileSync(new URL("../../../models/string_tube_unlike.json", import.meta.url), "utf8")));

const tune = (d: ModelDocument, name: string, value: number | string) => setModelParameter(d, name, { value });

describe("the read-only rule: tuning", () => {
  it("a parameter's number replaced by another number is tuning, however many parameters", () => {
    expect(isTuning(shared, shared)).toBe(true);
    expect(isTuning(shared, tune(shared, "Ks1", 2000))).toBe(true);
    expect(isTuning(shared, tune(tune(shared, "Ks1", 2000), "tau0", 0))).toBe(true);
    // outside the slider's range too: the value field takes any number
    expect(isTuning(shared, tune(shared, "Ks1", 5e7))).toBe(true);
  });

  it("a parameter becoming an expression, or an expression changed, is a law: refused", () => {
    expect(isTuning(shared, tune(shared, "Ks1", "2*Ks2"))).toBe(false);
    const withExpression = tune(shared, "Ks1", "2*Ks2");
    expect(isTuning(withExpression, tune(withExpression, "Ks1", "3*Ks2"))).toBe(false);
    expect(isTuning(withExpression, tune(withExpression, "Ks1", 1000))).toBe(false);
    expect(isTuning(shared, tune(shared, "Ks1", Number.NaN))).toBe(false);
  });

  it("a parameter's range, unit or description, or adding and removing one, is refused", () => {
    expect(isTuning(shared, setModelParameter(shared, "Ks1", { max: 1e9 }))).toBe(false);
    expect(isTuning(shared, setModelParameter(shared, "Ks1", { unit: "kN/m" }))).toBe(false);
    expect(isTuning(shared, setModelParameter(shared, "Ks1", { description: "stiffer" }))).toBe(false);
    expect(isTuning(shared, setModelParameter(shared, "k_new", { value: 1 }))).toBe(false);
    expect(isTuning(shared, deleteModelParameter(shared, "Ks1"))).toBe(false);
  });

  it("structure, names, element laws, plots, settings and layout are refused", () => {
    const first = shared.elements[0].id;
    const resistor = shared.elements.find((e) => e.type === "R")!;
    const [param] = Object.keys(resistor.parameters ?? {});
    const edits: [string, ModelDocument][] = [
      ["delete an element", deleteItems(shared, [first], [])],
      ["delete a bond", deleteItems(shared, [], [shared.bonds[0].id])],
      ["add an element", addElement(shared, library, "C", { x: 0, y: 0 }).doc],
      ["rename an element", renameElement(shared, first, "Zed")],
      ["rename the model", setName(shared, "mine")],
      ["an element's parameter", setElementParameter(shared, library, resistor.id, param, 42)],
      ["the plots", setPlots(shared, shared.plots.slice(1))],
      ["the simulation", { ...shared, simulation: { ...shared.simulation, t_end: 9 } }],
      ["the layout", moveElements(shared, { [first]: { x: 999, y: 999 } })],
    ];
    for (const [what, after] of edits) {
      expect(after, what).not.toEqual(shared);
      expect(isTuning(shared, after), what).toBe(false);
    }
  });

  it("lists the tuned parameters and resets them to the shared values, nothing else", () => {
    const tuned = tune(tune(shared, "Rs1", 5), "Ks1", 2000);
    expect(tunedParameters(tuned, shared)).toEqual(["Ks1", "Rs1"]);
    const back = resetTuning(tuned, shared);
    expect(back).toEqual(shared);
    expect(isTuning(tuned, back)).toBe(true);
    expect(resetTuning(shared, shared)).toBe(shared);
  });
});

describe("a parameter's slider scale", () => {
  it("is logarithmic over more than two decades, linear otherwise", () => {
    expect(isLogSlider(1e3, 1e6)).toBe(true);
    expect(isLogSlider(1, 100)).toBe(false);
    expect(isLogSlider(0, 1e6)).toBe(false); // no log scale through zero
    expect(isLogSlider(-1e6, -1e3)).toBe(false);
    // Each decade of Ks1 1e3..1e6 gets a third of the slider.
    expect(sliderPosition(1e4, 1e3, 1e6)).toBeCloseTo(SLIDER_STEPS / 3, 6);
    expect(sliderPosition(1e5, 1e3, 1e6)).toBeCloseTo((2 * SLIDER_STEPS) / 3, 6);
    expect(sliderValue(SLIDER_STEPS / 2, 1e3, 1e6)).toBe(31620);
    expect(sliderPosition(5, 0, 10)).toBe(SLIDER_STEPS / 2);
    expect(sliderValue(SLIDER_STEPS / 4, 0, 10)).toBe(2.5);
  });

  it("shows a value without moving it: 100000 stays 100000 until pulled", () => {
    // The position is fractional (not snapped to a step): the value is never recomputed from it.
    const at = sliderPosition(1e5, 1e3, 1e6);
    expect(Number.isInteger(at)).toBe(false);
    // One step either way is a small move on the log scale, not a jump of a decade.
    const up = sliderValue(Math.ceil(at), 1e3, 1e6);
    const down = sliderValue(Math.floor(at), 1e3, 1e6);
    expect(up).toBeGreaterThan(1e5);
    expect(down).toBeLessThan(1e5);
    expect(up / down).toBeLessThan(1.01);
    // The ends are the range's ends exactly; out-of-range values sit at the ends.
    expect(sliderValue(0, 1e3, 1e6)).toBe(1e3);
    expect(sliderValue(SLIDER_STEPS, 1e3, 1e6)).toBe(1e6);
    expect(sliderPosition(5e7, 1e3, 1e6)).toBe(SLIDER_STEPS);
    expect(sliderPosition(-1, 1e3, 1e6)).toBe(0);
  });
});
