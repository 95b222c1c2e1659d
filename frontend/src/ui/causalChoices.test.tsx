// @vitest-environment jsdom
/**
 * "Show the other valid assignments": the stepper lists the assignments the server gives, steps
 * through them (the canvas overlay shows each one's strokes), marks the equation lines that
 * differ from the current ones, and Apply fixes the strokes it needs on the document (undoable).
 */
import { cleanup, fireEvent, render, screen, waitFor } from "@testing-library/react";
import { afterEach, describe, expect, it, vi } from "vitest";
import type { AssignmentsResult, CausalAssignment } from "../api/wire";
import { applyOverrides, compareEquations, describeAssignment } from "../core/causalChoices";
import { emptyDocument, type ModelDocument } from "../core/document";
import { EditorStore } from "../core/store";

const assignments = vi.fn<(model: ModelDocument) => Promise<AssignmentsResult>>();
vi.mock("../api/classroom", () => ({ classroomApi: { assignments: (m: ModelDocument) => assignments(m) } }));

const { CausalChoices } = await import("./CausalChoices");

afterEach(() => {
  cleanup();
  assignments.mockReset();
});

function twoCapacitors(): ModelDocument {
  return {
    ...emptyDocument(),
    elements: [
      { id: "S", type: "Sf", parameters: { flow: "sin(t)" } },
      { id: "J", type: "0" },
      { id: "C1", type: "C" },
      { id: "C2", type: "C" },
    ],
    bonds: [
      { id: "b1", from: "S", to: "J" },
      { id: "b2", from: "J", to: "C1" },
      { id: "b3", from: "J", to: "C2" },
    ],
  };
}

function assignment(over: Partial<CausalAssignment>): CausalAssignment {
  return {
    strokes: {},
    storage: {},
    cost: [1, 0],
    scap: false,
    overrides: {},
    applicable: true,
    differs: [],
    equations: [],
    definitions: [],
    problems: [],
    ...over,
  };
}

const first = assignment({
  scap: true,
  strokes: { b1: "from", b2: "from", b3: "to" },
  storage: { C1: "integral", C2: "derivative" },
  equations: [{ state: "C1.q", latex: "\\dot{q}_{C1} = f_1", bonds: [], elements: [] }],
  definitions: [{ name: "e_J", latex: "e_J = q_{C1}", bonds: [], elements: [] }],
});
const second = assignment({
  strokes: { b1: "from", b2: "to", b3: "from" },
  storage: { C1: "derivative", C2: "integral" },
  overrides: { b2: "to" },
  differs: ["b2", "b3"],
  equations: [{ state: "C2.q", latex: "\\dot{q}_{C2} = f_1", bonds: [], elements: [] }],
  definitions: [{ name: "e_J", latex: "e_J = q_{C1}", bonds: [], elements: [] }],
});

describe("the helpers", () => {
  it("mark the lines one side has and the other has not", () => {
    const c = compareEquations(first, second);
    expect(c.current.map((l) => l.differs)).toEqual([true, false]);
    expect(c.other.map((l) => l.differs)).toEqual([true, false]);
  });

  it("apply overrides as strokes fixed by hand on the named bonds only", () => {
    const d = applyOverrides(twoCapacitors(), { b2: "to" });
    expect(d.bonds.map((b) => b.causality ?? null)).toEqual([null, { stroke: "to", strength: "fixed" }, null]);
    const same = twoCapacitors();
    expect(applyOverrides(same, {})).toBe(same);
  });

  it("describe an assignment by its storage in derivative causality", () => {
    expect(describeAssignment(second, 1, 2)).toBe("Assignment 2 of 2: differs on b2, b3; derivative causality: C1");
    expect(describeAssignment(first, 0, 2)).toContain("the current one");
  });
});

describe("the stepper", () => {
  it("steps to the other assignment, shows its strokes and differing lines, and applies it", async () => {
    const store = new EditorStore(twoCapacitors());
    assignments.mockResolvedValue({ assignments: [first, second], complete: true, stopped: null, limit: 64, cost: [1, 0] });
    render(<CausalChoices store={store} />);
    fireEvent.click(screen.getByTestId("choices-list"));
    await waitFor(() => expect(screen.getByTestId("choices-position").getAttribute("data-count")).toBe("2"));
    expect(assignments).toHaveBeenCalledTimes(1);
    expect((screen.getByTestId("choices-apply") as HTMLButtonElement).disabled).toBe(true); // SCAP's own
    expect(store.getState().overlay ?? null).toBeNull();

    fireEvent.click(screen.getByTestId("choices-next"));
    expect(screen.getByTestId("choices-position").textContent).toContain("derivative causality: C1");
    expect(store.getState().overlay).toMatchObject({ mode: "choices", strokes: second.strokes, bonds: ["b2", "b3"] });
    const other = screen.getAllByTestId("choice-other-line").map((l) => l.getAttribute("data-differs"));
    expect(other).toEqual(["true", "false"]);
    expect(screen.getAllByTestId("choice-current-line")[0].getAttribute("data-differs")).toBe("true");

    fireEvent.click(screen.getByTestId("choices-apply"));
    expect(store.getState().doc.bonds[1].causality).toEqual({ stroke: "to", strength: "fixed" });
    // the document changed: the list is stale and the canvas shows the analysis again
    await waitFor(() => expect(store.getState().overlay ?? null).toBeNull());
    expect(screen.getByText(/The model changed/)).toBeTruthy();
    store.undo();
    expect(store.getState().doc.bonds[1].causality).toBeUndefined();
  });

  it("says so when the graph has no free choice", async () => {
    const store = new EditorStore(twoCapacitors());
    assignments.mockResolvedValue({ assignments: [first], complete: true, stopped: null, limit: 64, cost: [1, 0] });
    render(<CausalChoices store={store} />);
    fireEvent.click(screen.getByTestId("choices-list"));
    await waitFor(() => expect(screen.getByTestId("choices-one")).toBeTruthy());
  });
});
