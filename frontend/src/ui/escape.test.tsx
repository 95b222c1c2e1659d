// @vitest-environment jsdom
/**
 * Escape closes the Open dialog and the Tour (issue #13), without also running the editor's own
 * Escape underneath; entering presenter mode drops a stale selection.
 */
import { cleanup, fireEvent, render, screen } from "@testing-library/react";
import { afterEach, describe, expect, it, vi } from "vitest";
import { addElement } from "../core/commands";
import { EditorStore } from "../core/store";
import { library, order } from "../test/fixtures";
import type { EngineSync } from "../api/sync";

vi.mock("../api/client", () => ({
  api: { library: vi.fn(async () => []), models: vi.fn(async () => []), libraryModel: vi.fn(async () => ({})) },
  ApiError: class extends Error {},
}));

import { OpenDialog } from "./OpenDialog";
import { Tour } from "./Tour";

afterEach(cleanup);

function store() {
  const s = new EditorStore();
  s.set({ library, libraryOrder: order });
  s.apply("add", (d) => addElement(d, library, "Se", { x: 0, y: 0 }).doc);
  s.select({ elements: ["Se1"] });
  return s;
}

describe("Escape", () => {
  it("closes Open… and stops there (the selection under it stays)", () => {
    const s = store();
    const onClose = vi.fn();
    const underneath = vi.fn();
    window.addEventListener("keydown", underneath);
    render(<OpenDialog store={s} onClose={onClose} />);
    expect(screen.getByTestId("open-dialog")).toBeTruthy();
    fireEvent.keyDown(document.body, { key: "Escape" });
    window.removeEventListener("keydown", underneath);
    expect(onClose).toHaveBeenCalledTimes(1);
    expect(underneath).not.toHaveBeenCalled();
  });

  it("closes the Tour", () => {
    const onClose = vi.fn();
    render(<Tour store={store()} sync={{} as EngineSync} onClose={onClose} />);
    fireEvent.keyDown(document.body, { key: "a" });
    expect(onClose).not.toHaveBeenCalled();
    fireEvent.keyDown(document.body, { key: "Escape" });
    expect(onClose).toHaveBeenCalledTimes(1);
  });
});

describe("entering presenter mode", () => {
  it("drops the editor's selection, armed element and open module", () => {
    const s = store();
    s.set({ armedType: "C", openModule: { path: ["Se1"] } });
    s.startPresenting();
    expect(s.getState().selection).toEqual({ elements: [], bonds: [] });
    expect(s.getState().armedType).toBeNull();
    expect(s.getState().openModule).toBeNull();
    expect(s.getState().doc.elements).toHaveLength(1); // the document is untouched
  });
});
