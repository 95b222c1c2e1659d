import { describe, expect, it } from "vitest";
import type { Diagnostic } from "../api/wire";
import { offeredParameter, sliderRange, unknownNames } from "./newParameter";

const unknown = (name: string): Diagnostic => ({
  code: "unknown-name",
  message: `element Se1, elements[0].parameters.effort: unknown name '${name}' at position 1`,
  severity: "error",
  elements: ["Se1"],
  bonds: [],
  field: "elements[0].parameters.effort",
});

describe("create parameter F0", () => {
  it("offers each unknown name of a field once, none already defined", () => {
    const problems = [unknown("F0"), unknown("w"), unknown("F0"), { ...unknown("x"), code: "bad-expression" }];
    expect(unknownNames(problems)).toEqual(["F0", "w"]);
    expect(unknownNames(problems, { w: { value: 1 } })).toEqual(["F0"]);
    expect(unknownNames([unknown("constructor")])).toEqual(["constructor"]); // own keys only
  });

  it("gives the field's unit in the domain and a slider around a default of 1", () => {
    const p = offeredParameter({ name: "F0", text: "F0", unit: "effort", domain: "rotation", replaced: 0, usedBy: "Se1 effort" });
    expect(p).toEqual({ value: 1, min: 0, max: 2, unit: "N·m", description: "created for Se1 effort" });
  });

  it("keeps the number it replaces, with a range around it", () => {
    const p = offeredParameter({ name: "J", text: "J", unit: "effort*time/flow", domain: "rotation", replaced: 0.25, usedBy: "I1 inertance" });
    expect([p.value, p.min, p.max, p.unit]).toEqual([0.25, 0, 0.5, "kg·m²"]);
    expect(offeredParameter({ name: "k", text: "k", unit: "effort/flow", domain: "generic", replaced: "a*b", usedBy: "R1" }).value).toBe(1);
  });

  it("gives no unit when the name is only part of the field", () => {
    const p = offeredParameter({ name: "F0", text: "2*F0*sin(t)", unit: "effort", domain: "translation", usedBy: "Se1 effort" });
    expect(p.unit).toBeUndefined();
    expect(offeredParameter({ name: "m", text: "m", unit: "-", domain: "rotation", usedBy: "TF1 modulus" }).unit).toBeUndefined();
  });

  it("ranges a slider on either side of zero", () => {
    expect(sliderRange(3)).toEqual({ min: 0, max: 6 });
    expect(sliderRange(-0.5)).toEqual({ min: -1, max: 0 });
    expect(sliderRange(0)).toEqual({ min: -1, max: 1 });
  });
});
