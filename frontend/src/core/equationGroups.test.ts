import { describe, expect, it } from "vitest";
import { emptyDocument } from "./document";
import { groupEquations, moduleOf } from "./equationGroups";

describe("state equations grouped by module", () => {
  const doc = {
    ...emptyDocument(),
    elements: [
      { id: "link1", type: "RigidBody" },
      { id: "hand", type: "module", module: "Palm" },
    ],
  };

  it("reads the instance off the state's prefix", () => {
    expect(moduleOf("link1__M_x.p")).toBe("link1");
    expect(moduleOf("hand__finger__K.q")).toBe("hand"); // the outermost instance
    expect(moduleOf("JA.p")).toBeNull();
    expect(moduleOf("__x")).toBeNull();
    expect(moduleOf(undefined)).toBeNull();
  });

  it("puts the model's own equations first, then one group per instance in order, named by type", () => {
    const eqs = [{ state: "link1__Jx.p" }, { state: "thetaA" }, { state: "hand__K.q" }, { state: "link1__R11" }, { state: "JA.p" }];
    const groups = groupEquations(eqs, doc);
    expect(groups.map((g) => [g.module, g.title, g.equations.map((e) => e.state)])).toEqual([
      [null, "", ["thetaA", "JA.p"]],
      ["link1", "link1 (RigidBody)", ["link1__Jx.p", "link1__R11"]],
      ["hand", "hand (Palm)", ["hand__K.q"]],
    ]);
  });

  it("gives a model without modules one group", () => {
    expect(groupEquations([{ state: "JA.p" }, { state: "Ks1.q" }], doc)).toHaveLength(1);
    expect(groupEquations([], doc)).toEqual([]);
  });
});
