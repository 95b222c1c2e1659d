// @vitest-environment jsdom
import { act, cleanup, fireEvent, render, screen } from "@testing-library/react";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { afterEach, describe, expect, it, vi } from "vitest";
import { readDocument } from "../core/convert";
import { EditorStore } from "../core/store";
import { View3D } from "./View3D";

afterEach(() => {
  cleanup();
  vi.unstubAllGlobals();
});

const finger = readDocument(JSON.parse(readFileSync(join(__dirname, "../../../models/two_link_finger.json"), "utf8")));

function editor() {
  const s = new EditorStore();
  s.load(finger);
  return s;
}

describe("View3D in the editor", () => {
  it("folds viser's control panel by default and pops out the same session with the panel open", () => {
    render(<View3D store={editor()} />);
    const src = screen.getByTestId("view3d-frame").getAttribute("src") ?? "";
    expect(src).toMatch(/^\/viser\/\?session=tab-[0-9a-f]{32}&panel=minimized$/);
    const session = new URL(src, "http://host").searchParams.get("session");
    const popout = screen.getByTestId("view3d-popout");
    expect(popout.getAttribute("href")).toBe(`/viser/?session=${session}`);
    expect(popout.getAttribute("target")).toBe("_blank");
    expect(popout.getAttribute("rel")).toContain("noopener");
  });

  it("enlarges the same view (no new page) and comes back with Escape, a click beside it or the button", () => {
    render(<View3D store={editor()} />);
    const view = screen.getByTestId("view3d");
    const frame = screen.getByTestId("view3d-frame");
    const enlarge = () => fireEvent.click(screen.getByTestId("view3d-enlarge"));

    enlarge();
    expect(view.dataset.enlarged).toBe("true");
    expect(view.classList.contains("bs-enlarged")).toBe(true);
    expect(screen.getByTestId("view3d-frame")).toBe(frame); // the viewer keeps its page and camera
    fireEvent.keyDown(window, { key: "Escape" });
    expect(view.dataset.enlarged).toBe("false");
    expect(screen.queryByTestId("view3d-backdrop")).toBeNull();

    enlarge();
    fireEvent.click(screen.getByTestId("view3d-backdrop"));
    expect(view.dataset.enlarged).toBe("false");

    enlarge();
    expect(screen.getByTestId("view3d-enlarge").getAttribute("aria-pressed")).toBe("true");
    enlarge();
    expect(view.dataset.enlarged).toBe("false");
    expect(screen.getByTestId("view3d-frame")).toBe(frame);
  });

  it("loads no viewer page when the server has no 3D view, and says so", async () => {
    const problem = { code: "viewer-off", message: "the 3D view is not running in this server", hint: "start the server without BONDSTUDIO_VIEWER=0" };
    vi.stubGlobal(
      "fetch",
      vi.fn(async () => new Response(JSON.stringify({ detail: [problem] }), { status: 503, headers: { "Content-Type": "application/json" } })),
    );
    const store = editor();
    render(<View3D store={store} />);
    expect(screen.getByTestId("view3d-frame")).toBeTruthy();
    await act(async () => {
      store.set({ result: { t: [0, 1], series: {}, columns: [], stats: {} } as never });
      await new Promise((r) => setTimeout(r, 20));
    });
    expect(screen.queryByTestId("view3d-frame")).toBeNull(); // no page answering the error's JSON into the frame
    expect(screen.getByTestId("view3d").textContent).toContain("the 3D view is not running in this server");
  });
});
