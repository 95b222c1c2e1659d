/** A value typed with a unit, converted to a field's unit (issue #18), as the server's pint does. */
import { describe, expect, it } from "vitest";
import { readUnit, valueWithUnit } from "./units";

describe("valueWithUnit", () => {
  it("converts to the field's unit", () => {
    expect(valueWithUnit("10 mm", "m")).toEqual({ kind: "value", value: 0.01 });
    expect(valueWithUnit("5 N/mm", "N/m")).toEqual({ kind: "value", value: 5000 });
    expect(valueWithUnit("2.5e3 g", "kg")).toEqual({ kind: "value", value: 2.5 });
    expect(valueWithUnit("90 deg", "rad")).toEqual({ kind: "value", value: Number((Math.PI / 2).toPrecision(12)) });
    expect(valueWithUnit("3 g·cm²", "kg·m²")).toEqual({ kind: "value", value: 3e-7 });
    expect(valueWithUnit("2 N m s/rad", "N·m·s/rad")).toEqual({ kind: "value", value: 2 });
    expect(valueWithUnit("1 mN/(m/s)", "N·s/m")).toEqual({ kind: "value", value: 0.001 });
    expect(valueWithUnit("1 L/min", "m³/s")).toEqual({ kind: "value", value: Number((1e-3 / 60).toPrecision(12)) });
  });

  it("names a unit of another dimension", () => {
    const r = valueWithUnit("5 N", "m");
    expect(r.kind).toBe("wrong");
    expect(r.kind === "wrong" && r.message).toBe("N is not a unit of m");
  });

  it("leaves numbers, expressions and units it does not know alone", () => {
    expect(valueWithUnit("0.01", "m")).toEqual({ kind: "none" });
    expect(valueWithUnit("2*k", "N/m")).toEqual({ kind: "none" });
    expect(valueWithUnit("k", "N/m")).toEqual({ kind: "none" });
    expect(valueWithUnit("3 furlong", "m")).toEqual({ kind: "unknown" });
    expect(valueWithUnit("3 mm", "furlong")).toEqual({ kind: "unknown" });
  });

  it("reads hostile unit text as no unit, never as code", () => {
    expect(readUnit("constructor")).toBeUndefined();
    expect(readUnit("__proto__")).toBeUndefined();
    expect(readUnit("m^99")).toBeUndefined();
    expect(readUnit("m".repeat(65))).toBeUndefined();
    expect(readUnit("<img src=x>")).toBeUndefined();
    expect(readUnit("((m")).toBeUndefined();
  });
});
