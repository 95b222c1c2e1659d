import { describe, expect, it } from "vitest";
import { liveModelKey, numericParameters } from "./live";
import { emptyDocument } from "../core/document";

describe("live channel keys", () => {
  const doc = { ...emptyDocument(), parameters: { K: { value: 2, min: 0, max: 4 }, g: { value: "2*K" } } };
  it("a slider pull (numeric value) keeps the key; an expression or topology change does not", () => {
    const pulled = { ...doc, parameters: { ...doc.parameters, K: { ...doc.parameters.K, value: 3 } } };
    expect(liveModelKey(pulled)).toBe(liveModelKey(doc));
    const expr = { ...doc, parameters: { ...doc.parameters, g: { value: "3*K" } } };
    expect(liveModelKey(expr)).not.toBe(liveModelKey(doc));
    const moved = { ...doc, layout: { elements: { X: { x: 1, y: 1 } } } };
    expect(liveModelKey(moved)).toBe(liveModelKey(doc));
    const t = { ...doc, simulation: { ...doc.simulation, t_end: 5 } };
    expect(liveModelKey(t)).not.toBe(liveModelKey(doc));
  });
  it("numericParameters sends only numbers", () => {
    expect(numericParameters(doc)).toEqual({ K: 2 });
  });
});
