// @vitest-environment jsdom
/** The toolbar's buttons come from the action objects: enabled, text and tooltip follow the state. */
import { act, cleanup, fireEvent, render, screen } from "@testing-library/react";
import { afterEach, describe, expect, it, vi } from "vitest";
import { actionById, ACTIONS, isEnabled, type ActionContext } from "../core/actions";
import { addBond, addElement } from "../core/commands";
import { EditorStore } from "../core/store";
import { library } from "../test/fixtures";
import { ActionButton } from "./ActionButton";

afterEach(cleanup);

function context(): ActionContext {
  const store = new EditorStore();
  store.apply("a", (d) => addElement(d, library, "Se", { x: 0, y: 0 }).doc);
  store.apply("a", (d) => addElement(d, library, "1", { x: 200, y: 0 }).doc);
  store.apply("b", (d) => addBond(d, library, "Se1", "j1_1").doc);
  return { store, clipboard: { current: null }, revisions: vi.fn(), fitView: vi.fn() };
}

describe("ActionButton", () => {
  it("is disabled while its action is, and runs it when clicked", () => {
    const ctx = context();
    render(<ActionButton action={actionById("reverse")} ctx={ctx} />);
    const button = screen.getByTestId("action-reverse") as HTMLButtonElement;
    expect(button.disabled).toBe(true);
    expect(button.title).toBe("Reverse bond direction (X)");
    act(() => ctx.store.select({ bonds: ["b1"] }));
    expect(button.disabled).toBe(false);
    fireEvent.click(button);
    expect(ctx.store.getState().doc.bonds[0]).toMatchObject({ from: "j1_1", to: "Se1" });
  });

  it("takes its text and tooltip from the state: undo names the step, the plots toggle says what it will do", () => {
    const ctx = context();
    render(
      <>
        <ActionButton action={actionById("undo")} ctx={ctx} />
        <ActionButton action={actionById("toggle-plots")} ctx={ctx} />
      </>,
    );
    expect(screen.getByTestId("action-undo").title).toBe("Undo b (Ctrl+Z)");
    expect(screen.getByTestId("action-toggle-plots").textContent).toBe("Hide plots");
    fireEvent.click(screen.getByTestId("action-toggle-plots"));
    expect(ctx.store.getState().plotsHidden).toBe(true);
    expect(screen.getByTestId("action-toggle-plots").textContent).toBe("Show plots");
  });

  it("a button with no keys keeps its own test id and has no tooltip; revisions wait for a saved model", () => {
    const ctx = context();
    render(<ActionButton action={actionById("revisions")} ctx={ctx} />);
    const button = screen.getByTestId("revisions") as HTMLButtonElement;
    expect(button.title).toBe("");
    expect(button.disabled).toBe(true);
    act(() => ctx.store.markSaved({ id: "m1", revision: 1 }));
    expect(button.disabled).toBe(false);
    fireEvent.click(button);
    expect(ctx.revisions).toHaveBeenCalledTimes(1);
  });
});

describe("the action list", () => {
  it("gives every toolbar action a button, and enabled() reads only the state it is given", () => {
    const ctx = context();
    const state = { ...ctx.store.getState(), selection: { elements: ["Se1"], bonds: [] } };
    expect(isEnabled(actionById("delete"), state, ctx)).toBe(true);
    expect(isEnabled(actionById("delete"), ctx.store.getState(), ctx)).toBe(false);
    for (const id of ["new", "open", "save", "revisions", "download", "upload", "undo", "redo", "reverse", "delete", "fit-view", "toggle-plots", "help"]) {
      expect(actionById(id).button, id).toBeDefined();
    }
    expect(() => actionById("no-such-action")).toThrow(/no action/);
    expect(ACTIONS.filter((a) => a.keys.length === 0).map((a) => a.id)).toEqual(["new", "open", "revisions", "download", "upload", "export-svg", "export-graph-png", "export-tex"]);
  });
});
