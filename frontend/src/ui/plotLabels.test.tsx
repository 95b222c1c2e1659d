// @vitest-environment jsdom
/** The plots label their Y axes with quantity and unit, name their series for people, and legends never read "-0". */
import { cleanup, render, screen } from "@testing-library/react";
import { afterEach, describe, expect, it, vi } from "vitest";

vi.hoisted(() => {
  if (!window.matchMedia) {
    window.matchMedia = ((q: string) => ({ matches: false, media: q, addListener() {}, removeListener() {}, addEventListener() {}, removeEventListener() {}, onchange: null, dispatchEvent: () => false })) as unknown as typeof window.matchMedia;
  }
  if (!("ResizeObserver" in window)) {
    (window as unknown as { ResizeObserver: unknown }).ResizeObserver = class {
      observe() {}
      disconnect() {}
    };
  }
});
type Series = { label?: string; value?: (u: unknown, v: number | null) => string };
type Axis = { label?: string };
const charts: { series: Series[]; axes: Axis[] }[] = [];
vi.mock("uplot", () => ({
  default: class {
    bbox = { height: 0 };
    constructor(opts: { series: Series[]; axes: Axis[] }, _data: unknown[][], el: HTMLElement) {
      charts.push({ series: opts.series, axes: opts.axes });
      el.appendChild(document.createElement("canvas"));
    }
    destroy() {}
    setData() {}
    setSize() {}
    setCursor() {}
    valToPos() {
      return 0;
    }
  },
}));
import prosthesis from "../../../models/active_prosthesis.json";
import { readDocument } from "../core/convert";
import { EditorStore } from "../core/store";
import { library, order } from "../test/fixtures";
import { Plots } from "./Plots";

afterEach(() => {
  cleanup();
  charts.length = 0;
});

function store(): EditorStore {
  const s = new EditorStore();
  s.set({ library, libraryOrder: order });
  const doc = readDocument(prosthesis);
  doc.plots = [
    { title: "Joint angles", signals: ["thetaA", "thetaP"] },
    { title: "Speeds", signals: ["A_b2.f", "omegaP"] },
    { title: "Mixed", signals: ["JA.p", "A_b2.e"] },
  ];
  s.load(doc);
  const t = [0, 0.5, 1];
  const series = Object.fromEntries(["thetaA", "thetaP", "A_b2.f", "omegaP", "JA.p", "A_b2.e"].map((n) => [n, [0, -1e-9, 1]]));
  s.set({ result: { t, series }, seriesNames: Object.keys(series), simulationStatus: "ok" });
  return s;
}

describe("plot labels", () => {
  it("labels each Y axis with its series' quantity and unit, and each series for people", () => {
    render(<Plots store={store()} onRun={async () => {}} />);
    expect(charts).toHaveLength(3);
    expect(charts.map((c) => c.axes[1].label)).toEqual(["angle (rad)", "angular velocity (rad/s)", "momentum, effort"]);
    expect(charts[0].axes[0].label).toBe("t (s)");
    expect(charts[1].series.map((s) => s.label)).toEqual(["t", "JA flow (omegaA) [rad/s]", "omegaP [rad/s]"]);
    expect(charts[2].series.map((s) => s.label)).toEqual(["t", "JA momentum", "JA effort"]);
    expect(screen.getByTestId("chart-1").dataset.yLabel).toBe("angular velocity (rad/s)");
  });
  it("writes legend values without -0", () => {
    render(<Plots store={store()} onRun={async () => {}} />);
    const value = charts[0].series[1].value!;
    expect(value(null, -0)).toBe("0");
    expect(value(null, -1e-9)).toBe("-1.000e-9");
    expect(value(null, 0.5)).toBe("0.5");
  });
  it("lists series in the picker by their names for people, with the raw name beside", () => {
    render(<Plots store={store()} onRun={async () => {}} />);
    const picker = screen.getByTestId("signals-1") as HTMLDetailsElement;
    picker.open = true;
    picker.dispatchEvent(new Event("toggle"));
    return new Promise<void>((done) =>
      setTimeout(() => {
        const label = screen.getByTestId("signal-1-A_b2.f").closest("label")!;
        expect(label.textContent).toBe("JA flow (omegaA) [rad/s] A_b2.f");
        done();
      }, 0),
    );
  });
});

import { fireEvent } from "@testing-library/react";
describe("X-Y plots", () => {
  it("plots a plot's series against the signal chosen for x, as an image", () => {
    render(<Plots store={store()} onRun={async () => {}} />);
    expect(screen.queryByTestId("xy-0")).toBeNull();
    fireEvent.change(screen.getByTestId("xaxis-0"), { target: { value: "omegaP" } });
    const xy = screen.getByTestId("xy-0");
    expect(xy.dataset.x).toBe("omegaP");
    expect(xy.dataset.signals).toBe("thetaA,thetaP");
    const img = xy.querySelector("img")!;
    expect(decodeURIComponent(img.src)).toContain("angular velocity (rad/s) — omegaP");
    expect(screen.queryByTestId("chart-0")).toBeNull();
    fireEvent.change(screen.getByTestId("xaxis-0"), { target: { value: "t" } });
    expect(screen.getByTestId("chart-0")).toBeTruthy();
  });
});
