import { describe, expect, it } from "vitest";
import { emptyDocument } from "./document";
import type { StrokeCheck } from "../api/wire";
import { currentChecks, exerciseOverlay, isExercise, setExercise, strokesToCheck, toggleStroke } from "./exercise";
import { diffDocuments } from "./history";

describe("exercise", () => {
  it("is a flag of the layout, one record in history", () => {
    const d = emptyDocument();
    expect(isExercise(d)).toBe(false);
    const e = setExercise(d, true);
    expect(isExercise(e)).toBe(true);
    expect(e.layout.elements).toBe(d.layout.elements);
    expect([...diffDocuments(d, e).keys()]).toEqual(["layout:exercise"]);
    expect(setExercise(e, true)).toBe(e);
    expect(isExercise(setExercise(e, false))).toBe(false);
    expect("exercise" in setExercise(e, false).layout).toBe(false);
  });

  it("a click on an end places the stroke there, a second click takes it away", () => {
    let s = toggleStroke({}, "b1", "to");
    expect(s).toEqual({ b1: "to" });
    s = toggleStroke(s, "b1", "from");
    expect(s).toEqual({ b1: "from" });
    s = toggleStroke(s, "b1", "from");
    expect(s).toEqual({});
  });

  it("sends every bond, null where no stroke is placed", () => {
    const d = emptyDocument();
    d.bonds = [
      { id: "b1", from: "a", to: "b" },
      { id: "b2", from: "b", to: "c" },
    ];
    expect(strokesToCheck(d, { b2: "to" })).toEqual({ b1: null, b2: "to" });
  });

  it("does not mark a bond still open (it has no stroke to be wrong)", () => {
    const checks: StrokeCheck[] = [
      { bond: "b1", given: "to", expected: "to", correct: true, reason: "consistent", status: "correct" },
      { bond: "b2", given: null, expected: "to", correct: false, reason: "no stroke placed; ...", status: "open" },
    ];
    expect(exerciseOverlay({ b1: "to" }, checks).marks).toEqual({ b1: { correct: true, reason: "consistent" } });
  });

  it("marks the checked strokes until they are changed", () => {
    const checks: StrokeCheck[] = [
      { bond: "b1", given: "to", expected: "to", correct: true, reason: "source", status: "correct" },
      { bond: "b2", given: "from", expected: "to", correct: false, reason: "not at j1: because", status: "wrong" },
    ];
    const strokes = { b1: "to", b2: "from" } as const;
    const o = exerciseOverlay({ ...strokes }, checks);
    expect(o).toMatchObject({ mode: "exercise", editable: true, strokes: { b1: "to", b2: "from" } });
    expect(o.marks).toEqual({ b1: { correct: true, reason: "source" }, b2: { correct: false, reason: "not at j1: because" } });
    expect(currentChecks(checks, { b1: "to", b2: "to" })!.map((c) => c.bond)).toEqual(["b1"]);
    expect(currentChecks(null, {})).toBeNull();
  });
});
