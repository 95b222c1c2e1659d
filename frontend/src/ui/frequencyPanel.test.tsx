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
// jsdom draws no canvas: a stand-in chart that keeps its options (the axes' labels, the log scale).
const charts = vi.hoisted(() => [] as { opts: { axes: { label?: string }[]; scales: { x: { distr?: number } } } }[]);
vi.mock("uplot", () => ({
  default: class {
    bbox = { height: 0 };
    cursor = { idx: null };
    constructor(
      readonly opts: never,
      _data: unknown,
      el: HTMLElement,
    ) {
      charts.push(this as never);
      el.appendChild(document.createElement("canvas"));
    }
    destroy() {}
    setData() {}
    setSize() {}
  },
}));
import { setModelParameter } from "../core/commands";
import type { ModelDocument } from "../core/document";
import type { Linearization } from "../core/frequency";
import { own } from "../core/keys";
import { EditorStore } from "../core/store";
import { hostileDocument, MARKUP } from "../test/hostile";
import { FrequencyPanel } from "./FrequencyPanel";

/** A mass-spring-damper's answer (m = 1, k = 100, b = 2: wn = 10 rad/s, zeta = 0.1), closed forms. */
function oscillator(input: string, output: string, storage: [string, string], note = "the strings are taut"): Linearization {
  const [m, k, b] = [1, 100, 2];
  const w = Array.from({ length: 50 }, (_, i) => 10 ** (-1 + (3 * i) / 49));
  const zeta = b / (2 * Math.sqrt(k * m));
  const wn = Math.sqrt(k / m);
  const re = -zeta * wn;
  const im = wn * Math.sqrt(1 - zeta * zeta);
  return {
    states: [storage[0], storage[1]],
    eigenvalues: [[re, im], [re, -im]],
    modes: [
      { eigenvalue: [re, im], frequency: wn, damping: zeta, shape: { [storage[0]]: [0, 1], [storage[1]]: [0.1, 0] }, participation: { [storage[0]]: 0.5, [storage[1]]: 0.5 } },
      { eigenvalue: [re, -im], frequency: wn, damping: zeta, shape: { [storage[0]]: [0, -1], [storage[1]]: [0.1, 0] }, participation: { [storage[0]]: 0.5, [storage[1]]: 0.5 } },
    ],
    frequency: w,
    responses: [{ input, output, magnitude: w.map((x) => 1 / Math.hypot(k - m * x * x, b * x)), phase: w.map((x) => (-Math.atan2(b * x, k - m * x * x) * 180) / Math.PI), poles: [[re, im], [re, -im]], zeros: [[-50, 0]], gain: 1 }],
    notes: [note],
  };
}

type Call = { url: string; body: Record<string, unknown> };
let calls: Call[] = [];

function mockFetch(answer: (c: Call) => { status?: number; body: unknown }) {
  vi.stubGlobal("fetch", async (url: string, init: RequestInit = {}) => {
    const c = { url, body: init.body ? JSON.parse(String(init.body)) : {} };
    calls.push(c);
    const a = answer(c);
    return new Response(JSON.stringify(a.body), { status: a.status ?? 200 });
  });
}

function storeOf(doc: ModelDocument, states: string[]): EditorStore {
  const store = new EditorStore(doc);
  store.set({ analysis: { ok: true, causality: {}, diagnostics: [], states: states.map((name) => ({ name, kind: "storage", element: null })) } });
  return store;
}

beforeEach(() => {
  calls = [];
  charts.length = 0;
});
afterEach(() => {
  cleanup();
  vi.unstubAllGlobals();
});

describe("FrequencyPanel", () => {
  it("linearises the open model with its first source and state, and shows the Bode in dB, the poles and the modes in Hz", async () => {
    const doc = hostileDocument();
    mockFetch((c) => ({ body: oscillator(String((c.body.inputs as string[])[0]), String((c.body.outputs as string[])[0]), ["__proto__.p", "constructor.q"], MARKUP) }));
    const store = storeOf(doc, ["__proto__.p", "constructor.q"]);
    render(<FrequencyPanel store={store} />);
    await waitFor(() => expect(screen.getByTestId("frequency-panel").dataset.status).toBe("ok"));
    expect(calls[0].url).toBe("/api/linearize");
    expect(calls[0].body).toMatchObject({ inputs: ["toString"], outputs: ["__proto__.p"], at: { t: 0 } });
    // magnitude in dB: 1/k at low frequency is -40 dB; the peak near wn is 1/(2 zeta k) = 5/k: -26 dB
    expect(Number(screen.getByTestId("freq-magnitude").dataset.first)).toBeCloseTo(20 * Math.log10(1 / Math.hypot(100 - 0.01, 0.2)), 3);
    const grid = oscillator("x", "y", ["a", "b"]).frequency;
    const onGrid = Math.max(...grid.map((x) => -20 * Math.log10(Math.hypot(100 - x * x, 2 * x))));
    expect(Number(screen.getByTestId("freq-bode").dataset.dbMax)).toBeCloseTo(onGrid, 3);
    expect(onGrid).toBeLessThan(20 * Math.log10(1 / (2 * 0.1 * 100 * Math.sqrt(1 - 0.01))) + 1e-9); // the resonance peak bounds it
    await waitFor(() => expect(charts).toHaveLength(2));
    expect(charts.map((c) => c.opts.scales.x.distr)).toEqual([3, 3]); // log frequency axes
    expect(charts.map((c) => c.opts.axes[1].label)).toEqual(["|G| (dB)", "phase (°)"]);
    expect(charts[1].opts.axes[0].label).toBe("ω (rad/s)");
    expect(screen.getAllByTestId("freq-pole")).toHaveLength(2);
    expect(screen.getAllByTestId("freq-zero")).toHaveLength(1);
    // one row for the conjugate pair: 10 rad/s = 1.592 Hz, zeta 0.1, both states
    const rows = screen.getByTestId("freq-modes").querySelectorAll("tbody tr");
    expect(rows).toHaveLength(1);
    expect(rows[0].textContent).toContain("1.592");
    expect(rows[0].textContent).toContain("10");
    expect(rows[0].textContent).toContain("0.1");
    expect(rows[0].textContent).toContain("__proto__.p, constructor.q");
    expect(Number((rows[0] as HTMLElement).dataset.frequencyHz)).toBeCloseTo(10 / (2 * Math.PI), 9);
  });

  it("shows names and notes as inert text", async () => {
    const doc = hostileDocument();
    mockFetch(() => ({ body: oscillator("toString", "__proto__.p", ["__proto__.p", "constructor.q"], MARKUP) }));
    render(<FrequencyPanel store={storeOf(doc, ["__proto__.p", "constructor.q"])} />);
    await waitFor(() => expect(screen.getByTestId("freq-notes").textContent).toContain(MARKUP));
    const panel = screen.getByTestId("frequency-panel");
    expect(panel.querySelector("img, iframe, script")).toBeNull();
    expect((window as { __pwned?: number }).__pwned).toBeUndefined();
    expect([...(screen.getByTestId("freq-output") as HTMLSelectElement).options].map((o) => o.value)).toEqual(["__proto__.p", "constructor.q", "constructor", "propertyIsEnumerable"]);
  });

  it("lights the storage elements of a clicked mode on the graph, and clears them on a second click", async () => {
    const doc = hostileDocument();
    mockFetch(() => ({ body: oscillator("toString", "__proto__.p", ["__proto__.p", "constructor.q"]) }));
    const store = storeOf(doc, ["__proto__.p", "constructor.q"]);
    render(<FrequencyPanel store={store} />);
    await waitFor(() => expect(screen.getByTestId("freq-mode-0")).toBeTruthy());
    fireEvent.click(screen.getByTestId("freq-mode-0"));
    expect(store.getState().overlay).toEqual({ mode: "modes", elements: ["__proto__", "constructor"] });
    expect(screen.getByTestId("freq-mode-0").getAttribute("aria-selected")).toBe("true");
    fireEvent.click(screen.getByTestId("freq-mode-0"));
    expect(store.getState().overlay).toBeNull();
  });

  it("shows the server's error in the panel", async () => {
    mockFetch(() => ({ status: 422, body: { detail: [{ code: "no-operating-point", message: "no equilibrium: the active link turns freely", field: "at", hint: "linearise about the state at a time" }] } }));
    render(<FrequencyPanel store={storeOf(hostileDocument(), [])} />);
    await waitFor(() => expect(screen.getByTestId("freq-error").textContent).toBe("no equilibrium: the active link turns freely (linearise about the state at a time)"));
  });

  it("asks again after a parameter change: at once when idle, else the newest change once the answer on its way is in", async () => {
    vi.useFakeTimers({ shouldAdvanceTime: true });
    try {
      const doc = hostileDocument();
      const pending: ((r: Response) => void)[] = [];
      vi.stubGlobal("fetch", (url: string, init: RequestInit = {}) => {
        calls.push({ url, body: JSON.parse(String(init.body)) });
        return new Promise<Response>((resolve) => pending.push(resolve));
      });
      const answer = (hz: number) => {
        const a = oscillator("toString", "__proto__.p", ["__proto__.p", "constructor.q"]);
        a.modes[0].frequency = 2 * Math.PI * hz;
        return new Response(JSON.stringify(a));
      };
      const shownHz = () => Number(screen.getByTestId("freq-mode-0").dataset.frequencyHz);
      const store = storeOf(doc, ["__proto__.p", "constructor.q"]);
      render(<FrequencyPanel store={store} />);
      await waitFor(() => expect(calls).toHaveLength(1));
      const tune = (v: number) => store.apply("Set hasOwnProperty", (d) => setModelParameter(d, "hasOwnProperty", { value: v }));
      act(() => tune(200));
      act(() => tune(300));
      await act(async () => {
        vi.advanceTimersByTime(200);
      });
      expect(calls).toHaveLength(1); // one request at a time: the two pulls wait for the first answer
      await act(async () => pending[0](answer(3)));
      await waitFor(() => expect(calls).toHaveLength(2)); // then only the newest pull is asked for
      expect(own((calls[1].body.model as ModelDocument).parameters, "hasOwnProperty")?.value).toBe(300);
      await act(async () => pending[1](answer(7)));
      await waitFor(() => expect(shownHz()).toBeCloseTo(7, 9));
      // Idle again: the next pull is asked for at once, with no timer to wait for.
      act(() => tune(400));
      await waitFor(() => expect(calls).toHaveLength(3));
      expect(own((calls[2].body.model as ModelDocument).parameters, "hasOwnProperty")?.value).toBe(400);
    } finally {
      vi.useRealTimers();
    }
  });
});
