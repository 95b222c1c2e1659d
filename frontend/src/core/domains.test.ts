import { describe, expect, it } from "vitest";
import elements from "../test/elements.json";
import { DOMAINS, domainOf, domainUnit, isDomain, signalUnit, stateUnit, type Domain } from "./domains";
import { emptyDocument } from "./document";
import { describeSeries } from "./signals";

/** Each library parameter's unit in a domain, by element type and parameter name. */
function unitsIn(domain: Domain): Record<string, string | undefined> {
  const out: Record<string, string | undefined> = {};
  for (const e of elements as { type: string; parameters: { name: string; unit: string }[] }[]) {
    for (const p of e.parameters) out[`${e.type}.${p.name}`] = domainUnit(p.unit, domain);
  }
  return out;
}

describe("physical domains", () => {
  it("read the element library's units in rotation", () => {
    const u = unitsIn("rotation");
    expect(u["Se.effort"]).toBe("N·m");
    expect(u["Sf.flow"]).toBe("rad/s");
    expect(u["I.inertance"]).toBe("kg·m²");
    expect(u["C.compliance"]).toBe("rad/(N·m)");
    expect(u["C.stiffness"]).toBe("N·m/rad");
    expect(u["R.resistance"]).toBe("N·m·s/rad");
    expect(u["TF.modulus"]).toBe("-"); // a ratio stays a ratio
  });

  it("read them in translation, electrical and hydraulic", () => {
    expect([unitsIn("translation")["Se.effort"], unitsIn("translation")["Sf.flow"], unitsIn("translation")["C.compliance"], unitsIn("translation")["I.inertance"], unitsIn("translation")["R.resistance"]]).toEqual(["N", "m/s", "m/N", "kg", "N·s/m"]);
    expect([unitsIn("electrical")["Se.effort"], unitsIn("electrical")["Sf.flow"], unitsIn("electrical")["C.compliance"], unitsIn("electrical")["I.inertance"], unitsIn("electrical")["R.resistance"]]).toEqual(["V", "A", "F", "H", "Ω"]);
    expect([unitsIn("hydraulic")["Se.effort"], unitsIn("hydraulic")["Sf.flow"], unitsIn("hydraulic")["C.compliance"], unitsIn("hydraulic")["I.inertance"], unitsIn("hydraulic")["R.resistance"]]).toEqual(["Pa", "m³/s", "m³/Pa", "Pa·s²/m³", "Pa·s/m³"]);
  });

  it("keep the derived names in the generic domain", () => {
    const u = unitsIn("generic");
    expect(u["I.inertance"]).toBe("effort*time/flow");
    expect(u["C.compliance"]).toBe("flow*time/effort");
    expect(u["Se.effort"]).toBe("effort");
  });

  it("are dimensionally consistent: inertance is effort·time/flow, compliance flow·time/effort", () => {
    // translation: N·s/(m/s) = N·s²/m = kg; (m/s)·s/N = m/N; electrical: V·s/A = H, A·s/V = F
    expect(domainUnit("effort*time/flow", "translation")).toBe("kg");
    expect(domainUnit("flow * time / effort", "electrical")).toBe("F");
    expect(stateUnit("p", "translation")).toBe("N·s");
    expect(stateUnit("q", "rotation")).toBe("rad");
    expect(stateUnit("q", "electrical")).toBe("C");
  });

  it("leave a unit that is no quantity of effort and flow as it is", () => {
    expect(domainUnit("s", "rotation")).toBe("s");
    expect(domainUnit("toString", "rotation")).toBe("toString");
    expect(domainUnit(undefined, "rotation")).toBeUndefined();
  });

  it("read a document's domain, generic when it has none or an unknown one", () => {
    expect(domainOf({})).toBe("generic");
    expect(domainOf({ domain: "rotation" })).toBe("rotation");
    expect(domainOf({ domain: "__proto__" })).toBe("generic");
    expect(DOMAINS.map((d) => d.domain).every(isDomain)).toBe(true);
    expect(DOMAINS).toHaveLength(5);
  });

  it("give a result's efforts, flows, states and powers their units in plots", () => {
    expect(["e", "f", "p", "q", "P", "E", "x"].map((v) => signalUnit(v, "electrical"))).toEqual(["V", "A", "Wb", "C", "W", "J", null]);
    expect(signalUnit("e", "generic")).toBeNull();
    const doc = {
      ...emptyDocument(),
      domain: "rotation" as const,
      elements: [{ id: "S", type: "Se" }, { id: "J", type: "1" }, { id: "JA", type: "I" }],
      bonds: [{ id: "b1", from: "S", to: "J" }, { id: "b2", from: "J", to: "JA" }],
      outputs: { omegaA: { expression: "b2.f", unit: "rpm" } },
    };
    const info = describeSeries(doc, ["b1.e", "b2.f", "JA.p", "b2.P"]);
    expect([info["b1.e"].unit, info["b1.e"].quantity]).toEqual(["N·m", "torque"]);
    expect(info["b2.f"].unit).toBe("rpm"); // an output's own unit comes first
    expect([info["JA.p"].unit, info["b2.P"].unit]).toEqual(["N·m·s", "W"]);
    expect(describeSeries({ ...doc, domain: "generic" }, ["b1.e"])["b1.e"].unit).toBeNull();
  });
});
