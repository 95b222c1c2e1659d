// @vitest-environment jsdom
import { act, cleanup, fireEvent, render, screen } from "@testing-library/react";
import { afterEach, describe, expect, it, vi } from "vitest";

// uPlot (imported with the bond charts) asks for matchMedia when it loads; jsdom has none.
vi.hoisted(() => {
  if (!window.matchMedia) {
    window.matchMedia = ((q: string) => ({ matches: false, media: q, addListener() {}, removeListener() {}, addEventListener() {}, removeEventListener() {}, onchange: null, dispatchEvent: () => false })) as unknown as typeof window.matchMedia;
  }
});
import { addElement } from "../core/commands";
import { EditorStore } from "../core/store";
import { library, order } from "../test/fixtures";
import { Diagnostics } from "./Diagnostics";
import { Inspector } from "./Inspector";
import { Palette } from "./Palette";

afterEach(cleanup);

function store() {
  const s = new EditorStore();
  s.set({ library, libraryOrder: order });
  return s;
}

describe("Palette", () => {
  it("lists the server's element types in its order, with their keys; a click arms one", () => {
    const s = store();
    render(<Palette store={s} />);
    const items = screen.getAllByRole("button").filter((b) => b.dataset.testid?.startsWith("palette-"));
    expect(items.map((b) => b.dataset.testid)).toEqual(order.map((t) => `palette-${t}`));
    expect(screen.getByTestId("palette-C").textContent).toContain("Capacitor");
    fireEvent.click(screen.getByTestId("palette-TF"));
    expect(s.getState().armedType).toBe("TF");
  });
});

describe("Inspector", () => {
  it("shows the selected element's parameters with units, commits on Enter as one undo step, shows errors inline", () => {
    const s = store();
    s.apply("add", (d) => addElement(d, library, "C", { x: 0, y: 0 }).doc);
    s.select({ elements: ["C1"] });
    render(<Inspector store={s} />);
    const field = screen.getByTestId("param-compliance") as HTMLInputElement;
    expect(field.value).toBe("1");
    expect(field.parentElement?.textContent).toContain("flow*time/effort");
    const steps = s.history.size;
    fireEvent.change(field, { target: { value: "2e-3" } });
    fireEvent.keyDown(field, { key: "Enter" });
    expect(s.getState().doc.elements[0].parameters).toEqual({ compliance: 0.002 });
    expect(s.history.size).toBe(steps + 1);
    // The server's answer about that field appears next to it.
    act(() => s.set({
      analysis: {
        ok: false,
        causality: {},
        diagnostics: [{ code: "bad-expression", message: "bad compliance", severity: "error", elements: ["C1"], field: "model.elements[0].parameters.compliance" }],
      },
    }));
    expect(screen.getByTestId("param-compliance-error").textContent).toContain("bad compliance");
  });
});

describe("Inspector of a read-only model", () => {
  it("disables every field and button that would edit, but keeps opening a module", () => {
    const s = store();
    s.apply("add", (d) => addElement(d, library, "C", { x: 0, y: 0 }).doc);
    s.apply("add", (d) => addElement(d, library, "RigidBody", { x: 200, y: 0 }).doc);
    s.set({ readOnly: true });
    s.select({ elements: ["C1"] });
    const { unmount } = render(<Inspector store={s} />);
    expect(screen.getByTestId("param-compliance").matches(":disabled")).toBe(true);
    expect(screen.getByTestId("field-id").matches(":disabled")).toBe(true);
    expect(screen.getByTestId("inspector").querySelector("fieldset")?.getAttribute("title")).toContain("make a copy");
    unmount();
    s.select({ elements: ["RigidBody1"] });
    render(<Inspector store={s} />);
    expect(screen.getByTestId("add-point").matches(":disabled")).toBe(true);
    expect(screen.getByTestId("open-module").matches(":disabled")).toBe(false);
    act(() => s.set({ readOnly: false }));
    expect(screen.getByTestId("add-point").matches(":disabled")).toBe(false);
  });
});

describe("Diagnostics", () => {
  it("clicking a problem selects the elements and bonds it names", () => {
    const s = store();
    s.apply("add", (d) => addElement(d, library, "Se", { x: 0, y: 0 }).doc);
    s.set({
      analysisStatus: "ok",
      analysis: {
        ok: false,
        causality: {},
        diagnostics: [{ code: "causal-conflict", message: "bond b2: two efforts", severity: "error", elements: ["Se1", "Se2"], bonds: ["b2"] }],
      },
    });
    render(<Diagnostics store={s} />);
    fireEvent.click(screen.getByTestId("diagnostic"));
    expect(s.getState().selection).toEqual({ elements: ["Se1", "Se2"], bonds: ["b2"] });
  });
});

describe("Inspector of a module", () => {
  it("shows a RigidBody's parameters from the library, edits a point as a vector and adds a point", () => {
    const s = store();
    s.apply("add", (d) => addElement(d, library, "RigidBody", { x: 0, y: 0 }).doc);
    s.select({ elements: ["RigidBody1"] });
    render(<Inspector store={s} />);
    expect(screen.getByTestId("inspector").dataset.module).toBe("true");
    expect((screen.getByTestId("param-mass") as HTMLInputElement).value).toBe("1");
    expect(screen.getByTestId("param-mass").parentElement?.textContent).toContain("kg");
    // a vector parameter as three fields
    expect((screen.getByTestId("param-inertia-y") as HTMLInputElement).value).toBe("0.001");
    const x = screen.getByTestId("point-P2-x") as HTMLInputElement;
    fireEvent.change(x, { target: { value: "L/2" } });
    fireEvent.keyDown(x, { key: "Enter" });
    expect(s.getState().doc.elements[0].points!.P2).toEqual(["L/2", 0, 0]);
    fireEvent.click(screen.getByTestId("add-point"));
    expect(Object.keys(s.getState().doc.elements[0].points!)).toEqual(["P1", "P2", "P3"]);
    expect(screen.getByTestId("module-port-P3").textContent).toContain("free");
    fireEvent.click(screen.getByTestId("open-module"));
    expect(s.getState().openModule).toEqual({ path: ["RigidBody1"] });
  });
});

describe("Palette of modules", () => {
  it("groups the module types after the primitives", () => {
    render(<Palette store={store()} />);
    const group = screen.getByTestId("palette-modules");
    expect(group.textContent).toContain("Modules");
    expect([...group.querySelectorAll("[data-testid^=palette-]")].map((b) => (b as HTMLElement).dataset.testid)).toEqual(["palette-RigidBody", "palette-CompliantJoint"]);
  });
});
