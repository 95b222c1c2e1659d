// @vitest-environment jsdom
/**
 * ui/Dialog: the focus goes into a dialog as it opens and back to its opener as it closes, Tab
 * goes round inside it, Escape closes only the one on top; in Open…, Escape while renaming a
 * saved model (or answering "Move to the trash?") cancels that and leaves the dialog open.
 */
import { act, cleanup, fireEvent, render, screen } from "@testing-library/react";
import { useState, type ReactNode } from "react";
import { afterEach, describe, expect, it, vi } from "vitest";
import type { EngineSync } from "../api/sync";
import type { SavedModelInfo } from "../api/wire";
import { EditorStore } from "../core/store";

const saved: SavedModelInfo = { id: "m1", name: "Pendulum <b>one</b>", revision: 2, created_at: "2026-12-01T10:00:00Z", updated_at: "2026-12-01T10:00:00Z" };

vi.mock("../api/client", () => ({
  api: {
    library: vi.fn(async () => []),
    models: vi.fn(async () => [saved]),
    libraryModel: vi.fn(async () => ({})),
    renameModel: vi.fn(async () => saved),
    deleteModel: vi.fn(async () => saved),
  },
  ApiError: class extends Error {},
}));

import { api } from "../api/client";
import { Dialog } from "./Dialog";
import { OpenDialog } from "./OpenDialog";
import { Tour } from "./Tour";

afterEach(() => {
  cleanup();
  vi.clearAllMocks();
});

/** A button that opens `dialog(close)`, as the toolbar's do. */
function Opener({ dialog }: { dialog: (close: () => void) => ReactNode }) {
  const [shown, setShown] = useState(false);
  return (
    <>
      <button type="button" data-testid="opener" onClick={() => setShown(true)}>
        Open it
      </button>
      {shown && dialog(() => setShown(false))}
    </>
  );
}

function escape() {
  fireEvent.keyDown(document.activeElement ?? document.body, { key: "Escape" });
}

async function openWith(dialog: (close: () => void) => ReactNode) {
  render(<Opener dialog={dialog} />);
  const opener = screen.getByTestId("opener");
  opener.focus();
  await act(async () => fireEvent.click(opener));
  return opener;
}

describe("a dialog's focus", () => {
  it("goes to the box of a dialog with no field of its own, and back to the opener on Escape", async () => {
    const opener = await openWith((close) => <Tour store={new EditorStore()} sync={{} as EngineSync} onClose={close} />);
    const tour = screen.getByTestId("tour");
    expect(document.activeElement).toBe(tour);
    expect(tour.getAttribute("aria-modal")).toBe("true");
    escape();
    expect(screen.queryByTestId("tour")).toBeNull();
    expect(document.activeElement).toBe(opener);
  });

  it("goes to the field that asks for it (Open's search), and back to the opener on Close", async () => {
    const opener = await openWith((close) => <OpenDialog store={new EditorStore()} onClose={close} />);
    expect(document.activeElement).toBe(screen.getByTestId("open-search"));
    fireEvent.click(screen.getByRole("button", { name: "Close" }));
    expect(screen.queryByTestId("open-dialog")).toBeNull();
    expect(document.activeElement).toBe(opener);
  });

  it("goes round inside the box with Tab and Shift+Tab", async () => {
    await openWith((close) => (
      <Dialog label="Two buttons" title="Two buttons" testId="two" onClose={close}>
        <button type="button">First</button>
        <button type="button" disabled>
          Off
        </button>
        <button type="button">Last</button>
      </Dialog>
    ));
    const close = screen.getByRole("button", { name: "Close" });
    const last = screen.getByRole("button", { name: "Last" });
    last.focus();
    fireEvent.keyDown(last, { key: "Tab" });
    expect(document.activeElement).toBe(close); // the header's Close is the first stop
    fireEvent.keyDown(close, { key: "Tab", shiftKey: true });
    expect(document.activeElement).toBe(last);
    // In between, Tab is the browser's own: nothing moves it here.
    const first = screen.getByRole("button", { name: "First" });
    first.focus();
    fireEvent.keyDown(first, { key: "Tab" });
    expect(document.activeElement).toBe(first);
  });
});

describe("Escape", () => {
  it("closes only the dialog on top", async () => {
    const outer = vi.fn();
    const inner = vi.fn();
    render(
      <Dialog label="Outer" title="Outer" testId="outer" onClose={outer}>
        <Opener
          dialog={(close) => (
            <Dialog
              label="Inner"
              title="Inner"
              testId="inner"
              onClose={() => {
                inner();
                close();
              }}
            >
              <p>inside</p>
            </Dialog>
          )}
        />
      </Dialog>,
    );
    expect(document.activeElement).toBe(screen.getByTestId("outer"));
    screen.getByTestId("opener").focus();
    await act(async () => fireEvent.click(screen.getByTestId("opener")));
    expect(document.activeElement).toBe(screen.getByTestId("inner"));
    escape();
    expect(inner).toHaveBeenCalledTimes(1);
    expect(outer).not.toHaveBeenCalled();
    expect(screen.queryByTestId("inner")).toBeNull();
    expect(document.activeElement).toBe(screen.getByTestId("opener")); // inside the outer dialog
    escape();
    expect(outer).toHaveBeenCalledTimes(1);
    expect(inner).toHaveBeenCalledTimes(1);
  });
});

describe("Escape in Open…", () => {
  it("while renaming cancels the rename only: the dialog stays, the name is not sent, a second Escape closes", async () => {
    const onClose = vi.fn();
    render(<OpenDialog store={new EditorStore()} onClose={onClose} />);
    const rename = await screen.findByTestId("rename-m1");
    fireEvent.click(rename);
    const input = screen.getByTestId("rename-input") as HTMLInputElement;
    expect(document.activeElement).toBe(input);
    fireEvent.change(input, { target: { value: "Half-typed" } });
    escape();
    expect(screen.queryByTestId("rename-input")).toBeNull();
    expect(screen.getByTestId("open-dialog")).toBeTruthy();
    expect(onClose).not.toHaveBeenCalled();
    expect(api.renameModel).not.toHaveBeenCalled();
    expect(document.activeElement).toBe(screen.getByTestId("rename-m1")); // back where the rename began
    // The name is as it was (as text), and the next rename starts from it.
    expect(screen.getByTestId("open-saved").textContent).toContain("Pendulum <b>one</b>");
    escape();
    expect(onClose).toHaveBeenCalledTimes(1);
  });

  it("on the trash question cancels the question only", async () => {
    const onClose = vi.fn();
    render(<OpenDialog store={new EditorStore()} onClose={onClose} />);
    fireEvent.click(await screen.findByTestId("delete-m1"));
    expect(document.activeElement).toBe(screen.getByTestId("confirm-delete-m1"));
    escape();
    expect(screen.queryByTestId("confirm-delete-m1")).toBeNull();
    expect(onClose).not.toHaveBeenCalled();
    expect(api.deleteModel).not.toHaveBeenCalled();
    expect(document.activeElement).toBe(screen.getByTestId("delete-m1"));
    escape();
    expect(onClose).toHaveBeenCalledTimes(1);
  });
});
