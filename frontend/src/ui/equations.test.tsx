// @vitest-environment jsdom
import { cleanup, render, screen } from "@testing-library/react";
import { afterEach, describe, expect, it } from "vitest";
import { emptyDocument } from "../core/document";
import { EditorStore } from "../core/store";
import { Equations } from "./Equations";

afterEach(cleanup);

function storeWith(states: string[]) {
  const s = new EditorStore();
  const doc = { ...emptyDocument(), elements: [{ id: "tip", type: "Se" }, { id: "link1", type: "RigidBody" }, { id: "j1", type: "CompliantJoint" }] };
  s.load(doc); // the document goes in through load (set takes derived state only)
  s.set({ analysis: { ok: true, causality: {}, diagnostics: [], equations: states.map((state) => ({ state, latex: `\\dot{x} = ${state.length}` })) } });
  return s;
}

describe("Equations", () => {
  it("puts a module instance's equations under one line, closed when the list is long", () => {
    const states = ["q1", ...Array.from({ length: 12 }, (_, i) => `link1__s${i}`), "j1__angle"];
    render(<Equations store={storeWith(states)} />);
    const link1 = screen.getByTestId("equations-of-link1") as HTMLDetailsElement;
    expect(link1.querySelector("summary")!.textContent).toBe("link1 (RigidBody) · 12 state equations");
    expect(link1.open).toBe(false);
    expect(link1.querySelectorAll('[data-testid^="equation-link1__"]')).toHaveLength(12);
    expect(screen.getByTestId("equations-of-j1").querySelector("summary")!.textContent).toBe("j1 (CompliantJoint) · 1 state equation");
    // the model's own equation stays in the open, first
    expect(screen.getByTestId("equation-q1").closest("details")).toBeNull();
  });

  it("opens the groups of a short list, and has none without modules", () => {
    const { unmount } = render(<Equations store={storeWith(["q1", "link1__a", "link1__b"])} />);
    expect((screen.getByTestId("equations-of-link1") as HTMLDetailsElement).open).toBe(true);
    unmount();
    render(<Equations store={storeWith(["q1", "q2"])} />);
    expect(document.querySelectorAll("details.bs-equation-group")).toHaveLength(0);
    expect(screen.getAllByTestId(/^equation-q/)).toHaveLength(2);
  });

  it("shows each state's unit: an observer's own, a momentum in the model's domain", () => {
    const s = new EditorStore();
    const doc = {
      ...emptyDocument(),
      domain: "rotation" as const,
      elements: [{ id: "JA", type: "I" }],
      observers: [{ name: "thetaA", integrand: "JA.f", unit: "rad" }],
    };
    s.load(doc);
    s.set({ analysis: { ok: true, causality: {}, diagnostics: [], equations: ["JA.p", "thetaA"].map((state) => ({ state, latex: "\\dot{x} = 0" })) } });
    render(<Equations store={s} />);
    expect(screen.getByTestId("equation-unit-thetaA").textContent).toBe("[rad]");
    expect(screen.getByTestId("equation-unit-JA.p").textContent).toBe("[N·m·s]");
  });
});
