// @vitest-environment jsdom
import { act, cleanup, fireEvent, render, screen } from "@testing-library/react";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { afterEach, describe, expect, it, vi } from "vitest";

// uPlot (imported with the plots) asks for matchMedia when it loads; jsdom has none.
vi.hoisted(() => {
  if (!window.matchMedia) {
    window.matchMedia = ((q: string) => ({ matches: false, media: q, addListener() {}, removeListener() {}, addEventListener() {}, removeEventListener() {}, onchange: null, dispatchEvent: () => false })) as unknown as typeof window.matchMedia;
  }
});
import { readDocument } from "../core/convert";
import { EditorStore } from "../core/store";
import { library, order } from "../test/fixtures";
import { ParameterSliders } from "./Parameters";
import { sliderPosition } from "../core/tuning";
import { PresenterLayout } from "./PresenterLayout";
import { PRESENTER_KEY, PresenterMode } from "../core/presenterMode";

afterEach(cleanup);

const stringTube = readDocument(JSON.parse(readFileSync(join(__dirname, "../../../models/string_tube_unlike.json"), "utf8")));

function store(doc = stringTube, readOnly = false) {
  const s = new EditorStore();
  s.load(doc, { readOnly });
  s.set({ library, libraryOrder: order });
  return s;
}

function fakeStorage(initial: Record<string, string> = {}) {
  const data = new Map(Object.entries(initial));
  return { getItem: (k: string) => data.get(k) ?? null, setItem: (k: string, v: string) => void data.set(k, v), data };
}

describe("PresenterMode", () => {
  it("starts as the browser kept it, shows itself as a class on the root, and keeps each change", () => {
    const storage = fakeStorage({ [PRESENTER_KEY]: "1" });
    const root = document.createElement("html");
    const mode = new PresenterMode(storage, root);
    expect(mode.get()).toBe(true);
    expect(root.classList.contains("bs-presenter")).toBe(true);
    const listener = vi.fn();
    mode.subscribe(listener);
    mode.set(false);
    expect(mode.get()).toBe(false);
    expect(root.classList.contains("bs-presenter")).toBe(false);
    expect(storage.data.get(PRESENTER_KEY)).toBe("0");
    expect(listener).toHaveBeenCalledTimes(1);
    mode.set(false); // no change, no news
    expect(listener).toHaveBeenCalledTimes(1);
    expect(new PresenterMode(fakeStorage(), null).get()).toBe(false);
  });
});

describe("PresenterLayout", () => {
  const onRun = () => Promise.resolve();
  it("shows the graph, the equations, the plots, the 3D view and the sliders, and no editing panels", () => {
    const s = store();
    render(<PresenterLayout store={s} graph={<div data-testid="the-graph" />} onRun={onRun} onTune={() => undefined} />);
    for (const panel of ["panel-graph", "panel-equations", "panel-plots", "panel-3d", "panel-sliders"]) expect(screen.getByTestId(panel)).toBeTruthy();
    expect(screen.getByTestId("panel-graph").contains(screen.getByTestId("the-graph"))).toBe(true);
    expect(screen.getByTestId("panel-equations").contains(screen.getByTestId("equations"))).toBe(true);
    expect(screen.getByTestId("panel-plots").contains(screen.getByTestId("plots"))).toBe(true);
    expect(screen.getByTestId("panel-3d").contains(screen.getByTestId("view3d"))).toBe(true);
    // viser's own control panel is asked to fold away
    expect(screen.getByTestId("view3d-frame").getAttribute("src")).toContain("panel=minimized");
    expect(screen.getByTestId("presenter-layout").className).toContain("with-scene");
    for (const editing of ["palette-Se", "inspector", "parameters", "signals"]) expect(screen.queryByTestId(editing)).toBeNull();
    // one slider per parameter with a range
    const ranged = Object.values(stringTube.parameters).filter((p) => typeof p.min === "number" && typeof p.max === "number").length;
    expect(screen.getByTestId("parameter-sliders").querySelectorAll('input[type="range"]').length).toBe(ranged);
  });

  it("a model without a 3D scene gives its space to the others", () => {
    const s = store({ ...stringTube, scene: null });
    render(<PresenterLayout store={s} graph={<div />} onRun={onRun} onTune={() => undefined} />);
    expect(screen.queryByTestId("panel-3d")).toBeNull();
    expect(screen.getByTestId("presenter-layout").className).not.toContain("with-scene");
  });
});

describe("ParameterSliders", () => {
  it("tunes a read-only shared model: the value moves, the run is asked for, nothing is dirty; Reset goes back", () => {
    const s = store(stringTube, true);
    const onTune = vi.fn();
    render(<ParameterSliders store={s} onTune={onTune} />);
    const slider = screen.getByTestId("slider-Ks1") as HTMLInputElement;
    fireEvent.pointerDown(slider);
    // The range input runs over positions (log scale for Ks1 1e3..1e6, core/tuning.ts).
    fireEvent.change(slider, { target: { value: String(Math.round(sliderPosition(200000, 1e3, 1e6))) } });
    fireEvent.pointerUp(slider);
    expect(s.getState().doc.parameters.Ks1.value).toBe(200000);
    expect(onTune).toHaveBeenCalled();
    expect(screen.getByTestId("slider-value-Ks1").textContent).toContain("2.000e+5");
    expect(s.dirty).toBe(false);
    expect(s.tuned).toEqual(["Ks1"]);
    act(() => s.resetTuning());
    expect(s.getState().doc.parameters.Ks1.value).toBe(stringTube.parameters.Ks1.value);
    expect(Number((screen.getByTestId("slider-Ks1") as HTMLInputElement).value)).toBeCloseTo(sliderPosition(stringTube.parameters.Ks1.value as number, 1e3, 1e6), 0);
  });
});
