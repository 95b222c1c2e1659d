import { describe, expect, it } from "vitest";
import { fieldProblems, parameterProblems } from "./problems";

// As the server answers a model with bad expressions (see /api/analyze's 422).
const diags = [
  { code: "bad-expression", message: "parameters.K.value: syntax error", field: "model.parameters.K.value", elements: [], severity: "error" },
  { code: "bad-expression", message: "element S1: '(' was never closed", field: "model.elements[0].parameters.effort", elements: ["S1"], severity: "error" },
  { code: "bad-expression", message: "element I1 initial", field: "model.elements[2].initial", elements: ["I1"], severity: "error" },
  { code: "causal-conflict", message: "bond b2", field: null, elements: ["S1"], severity: "error" },
];

describe("problems next to fields", () => {
  it("finds an element's field by element and field name", () => {
    expect(fieldProblems(diags, "S1", "effort").map((d) => d.message)).toEqual(["element S1: '(' was never closed"]);
    expect(fieldProblems(diags, "S1", "initial")).toEqual([]);
    expect(fieldProblems(diags, "I1", "initial")).toHaveLength(1);
    expect(fieldProblems(diags, "I1", "effort")).toEqual([]);
  });
  it("finds a model parameter's problems, not an element's", () => {
    expect(parameterProblems(diags, "K")).toHaveLength(1);
    expect(parameterProblems(diags, "Ks")).toEqual([]);
    expect(parameterProblems(diags, "effort")).toEqual([]);
  });
});
