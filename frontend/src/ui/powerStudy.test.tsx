// @vitest-environment jsdom
import { act, cleanup, fireEvent, render, screen, waitFor } from "@testing-library/react";
import { afterEach, beforeEach, describe, expect, it, vi } from "vitest";

// uPlot asks for matchMedia when it loads, and charts watch their size; jsdom has neither.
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
// jsdom draws no canvas: a stand-in chart that records what it was given.
vi.mock("uplot", () => ({
  default: class {
    bbox = { height: 0 };
    constructor(_opts: unknown, _data: unknown, el: HTMLElement) {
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
import { emptyDocument, type ModelDocument } from "../core/document";
import { EditorStore } from "../core/store";
import { tick } from "./Plots";
import { PowerView } from "./PowerView";
import { StudyPanel } from "./StudyPanel";

function model(): ModelDocument {
  return {
    ...emptyDocument("m"),
    parameters: { KP: { value: 20, unit: "N m/rad", min: 0.5, max: 100 }, KD: { value: 0.02, min: 0, max: 0.2 }, x0: { value: 1 } },
    elements: [{ id: "Se1", type: "Se" }],
    observers: [{ name: "thetaA", integrand: "0" }, { name: "thetaP", integrand: "0" }],
  };
}

const POWER = {
  t: [0, 1],
  series: { input: [0, 1], external: [0, 0.5], stored: [0, 0.5], dissipated: [0, 1], residual: [0, 0] },
  elements: { Se1: [0, 1] },
  table: [
    { element: "R1", role: "dissipated", energy: 1, peak_power: 1 },
    { element: "Se1", role: "input", energy: 1, peak_power: 1 },
    { element: "C1", role: "stored", energy: 0.5, peak_power: 0.5, energy_start: 0, energy_end: 0.5 },
  ],
  totals: { input: 1, external: 0.5, stored: 0.5, dissipated: 1, supplied: 1.5, balance_error: 2.1e-8, relative_error: 2.1e-8 },
  stats: {},
};

type Call = { method: string; url: string; body: unknown };
let calls: Call[] = [];

function mockFetch(answer: (c: Call) => unknown) {
  vi.stubGlobal("fetch", async (url: string, init: RequestInit = {}) => {
    const c = { method: init.method ?? "GET", url, body: init.body ? JSON.parse(String(init.body)) : undefined };
    calls.push(c);
    const data = answer(c);
    return new Response(JSON.stringify(data), { status: c.method === "POST" && url === "/api/studies" ? 202 : 200 });
  });
}

beforeEach(() => {
  calls = [];
  vi.stubGlobal("WebSocket", undefined); // follow studies by polling
});
afterEach(() => {
  cleanup();
  vi.unstubAllGlobals();
});

describe("PowerView", () => {
  it("asks /api/power for the open model and shows the balance error and the table by role", async () => {
    mockFetch(() => POWER);
    const store = new EditorStore(model());
    render(<PowerView store={store} />);
    await waitFor(() => expect(screen.getByTestId("power-view").dataset.status).toBe("ok"));
    expect(calls[0].url).toBe("/api/power");
    expect((calls[0].body as { model: ModelDocument }).model.name).toBe("m");
    expect(screen.getByTestId("power-balance").textContent).toContain("balance error 2.1e-8 of the input energy");
    expect(screen.getByTestId("power-balance").className).toContain("ok");
    const rows = [...screen.getByTestId("power-table").querySelectorAll("tbody tr")].map((r) => r.getAttribute("data-role"));
    expect(rows).toEqual(["input", "stored", "dissipated"]);
    expect(screen.getByTestId("power-row-C1").textContent).toContain("0 → 0.5");
  });
});

describe("axis ticks", () => {
  it("leave the splits a log axis does not label (null) blank instead of failing the chart", () => {
    // a study over a log-spaced parameter drew no chart: uPlot's log axis passes null splits
    expect([null, 1e4, undefined, Number.NaN, 0, 2.5e-7].map(tick)).toEqual(["", "10000", "", "", "0", "2.5e-7"]);
  });
});

describe("StudyPanel", () => {
  it("offers the ranged parameters, sends the study, follows it to the end and draws the line", async () => {
    let polls = 0;
    mockFetch((c) => {
      if (c.url === "/api/studies/measures")
        return [
          { kind: "peak", description: "largest value", needs: ["signal"] },
          { kind: "max_abs_difference", description: "tracking error", needs: ["signal", "other"] },
        ];
      if (c.url === "/api/studies") return { id: "s1", status: "queued", done: 0, total: 3, progress: "/api/studies/s1/progress", created_at: "" };
      polls += 1;
      return polls < 2
        ? { id: "s1", status: "running", done: 1, total: 3, progress: "", created_at: "" }
        : { id: "s1", status: "done", done: 3, total: 3, progress: "", created_at: "",
            result: { axes: [{ parameter: "KP", values: [1, 2, 3] }], measure: { kind: "max_abs_difference", signal: "thetaA", other: "thetaP" }, values: [3, 2, 1], shape: [3], failures: [] } };
    });
    const store = new EditorStore(model());
    render(<StudyPanel store={store} />);
    const param = screen.getByTestId("study-parameter-0") as HTMLSelectElement;
    expect([...param.options].map((o) => o.value)).toEqual(["KP", "KD"]);
    await waitFor(() => expect(screen.getByTestId("study-measure-kind").querySelectorAll("option")).toHaveLength(2));
    fireEvent.change(screen.getByTestId("study-measure-kind"), { target: { value: "max_abs_difference" } });
    fireEvent.change(screen.getByTestId("study-spacing-0"), { target: { value: "linear" } });
    fireEvent.change(screen.getByTestId("study-start-0"), { target: { value: "1" } });
    fireEvent.change(screen.getByTestId("study-stop-0"), { target: { value: "3" } });
    fireEvent.change(screen.getByTestId("study-count-0"), { target: { value: "3" } });
    fireEvent.change(screen.getByTestId("study-signal"), { target: { value: "thetaA" } });
    fireEvent.change(screen.getByTestId("study-other"), { target: { value: "thetaP" } });
    expect(screen.getByTestId("study-run").textContent).toContain("3 runs");
    await act(async () => {
      fireEvent.click(screen.getByTestId("study-run"));
    });
    const sent = calls.find((c) => c.url === "/api/studies")!.body as Record<string, unknown>;
    expect(sent.axes).toEqual([{ parameter: "KP", start: 1, stop: 3, count: 3, spacing: "linear" }]);
    expect(sent.measure).toEqual({ kind: "max_abs_difference", signal: "thetaA", other: "thetaP" });
    await waitFor(() => expect(screen.getByTestId("study-progress").dataset.status).toBe("done"), { timeout: 5000 });
    expect(screen.getByTestId("study-progress").dataset.done).toBe("3");
    expect(screen.getByTestId("study-line").dataset.points).toBe("3");
  });

  it("says so when the model has no parameter with a range", () => {
    mockFetch(() => []);
    const store = new EditorStore({ ...model(), parameters: { x0: { value: 1 } } });
    render(<StudyPanel store={store} />);
    expect(screen.getByTestId("study-panel").textContent).toContain("has none");
  });
});
