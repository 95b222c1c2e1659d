// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen, waitFor } from "@testing-library/react";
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
// jsdom draws no canvas: a stand-in chart that keeps its options and data (labels, strokes, bands).
type Chart = { opts: { series: { label?: string; stroke?: string; width?: number }[]; bands?: { series: number[] }[] }; data: unknown[][] };
const charts = vi.hoisted(() => [] as Chart[]);
vi.mock("uplot", () => ({
  default: class {
    bbox = { height: 0 };
    series: unknown[] = [];
    constructor(
      readonly opts: never,
      readonly data: never,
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
import type { ModelDocument } from "../core/document";
import { EditorStore } from "../core/store";
import { hostileDocument, MARKUP } from "../test/hostile";
import { SensitivityPanel } from "./SensitivityPanel";

type Call = { method: string; url: string; body: Record<string, unknown> | undefined };
let calls: Call[] = [];

function mockFetch(answer: (c: Call) => unknown) {
  vi.stubGlobal("fetch", async (url: string, init: RequestInit = {}) => {
    const c = { method: init.method ?? "GET", url, body: init.body ? JSON.parse(String(init.body)) : undefined };
    calls.push(c);
    return new Response(JSON.stringify(answer(c)), { status: c.method === "POST" && url === "/api/montecarlo" ? 202 : 200 });
  });
}

beforeEach(() => {
  calls = [];
  charts.length = 0;
  vi.stubGlobal("WebSocket", undefined); // follow the Monte Carlo by polling
});
afterEach(() => {
  cleanup();
  vi.unstubAllGlobals();
});

/** The hostile model's answer: its parameters (prototype names) ranked, a note of markup. */
function answerFor(vary: string[], output: string) {
  const t = [0, 0.5, 1];
  return {
    t,
    outputs: [output],
    parameters: vary,
    values: Object.fromEntries(vary.map((p) => [p, 1])),
    normalised: Object.fromEntries([[output, Object.fromEntries(vary.map((p, i) => [p, [null, i + 1, -(i + 1)]]))]]),
    derivative: {},
    ranking: Object.fromEntries([[output, [...vary].reverse().map((p, i) => ({ parameter: p, score: 1 / (i + 1), peak: vary.length - i, peak_t: 0.5 }))]]),
    notes: [{ code: "note", message: `note ${MARKUP}` }],
    runs: 1 + 2 * vary.length,
  };
}

describe("SensitivityPanel", () => {
  it("sends the document's numeric parameters and the chosen output; hostile names are text, the row highlights its curve", async () => {
    mockFetch((c) => {
      const body = c.body as { vary: string[]; outputs: string[] };
      return answerFor(body.vary, body.outputs[0]);
    });
    const doc = hostileDocument();
    const store = new EditorStore(doc);
    store.set({ seriesNames: ["toString", "constructor", "__proto__.p"] });
    render(<SensitivityPanel store={store} />);
    // Every parameter given as a number is offered and checked: the hostile model's four.
    const boxes = screen.getAllByTestId("sens-parameter") as HTMLInputElement[];
    expect(boxes.map((b) => b.dataset.name)).toEqual(Object.keys(doc.parameters));
    expect(boxes.every((b) => b.checked)).toBe(true);
    // The default output is the document's first named signal (an observer named toString).
    expect(screen.getAllByTestId("sens-outputs-chip").map((c) => c.dataset.name)).toEqual(["toString"]);
    fireEvent.click(boxes[3]); // valueOf off
    fireEvent.click(screen.getByTestId("sens-run"));
    await waitFor(() => expect(screen.getByTestId("sens-section").dataset.status).toBe("ok"));

    const call = calls.find((c) => c.url === "/api/sensitivity")!;
    expect(call.body!.vary).toEqual(["__proto__", "hasOwnProperty", "isPrototypeOf"]);
    expect(call.body!.outputs).toEqual(["toString"]);
    expect(String(call.body!.run)).toMatch(/^[0-9a-f]{32}$/);
    expect(new Map(Object.entries((call.body!.model as ModelDocument).parameters)).get("hasOwnProperty")?.value).toBe(100);

    // Ranked as answered (reversed), names as text; markup stays text everywhere.
    const rows = screen.getAllByTestId("sens-row");
    expect(rows.map((r) => r.dataset.parameter)).toEqual(["isPrototypeOf", "hasOwnProperty", "__proto__"]);
    expect(rows[2].textContent).toContain("__proto__");
    expect(screen.getByTestId("sens-notes").textContent).toContain(MARKUP);
    expect(document.querySelector("img, iframe")).toBeNull();
    // (the chart is made in an effect after the answer is shown: on a busy machine, later)
    await waitFor(() => expect(charts.length).toBeGreaterThan(0));
    const chart = charts[charts.length - 1];
    expect(chart.opts.series.slice(1).map((s) => s.label)).toEqual(["__proto__", "hasOwnProperty", "isPrototypeOf"]);
    expect(chart.data[1]).toEqual([null, 1, -1]);

    // A row highlights its curve (wider, the others faded); again, none.
    fireEvent.click(rows[1]);
    await waitFor(() => expect(screen.getByTestId("sens-chart").dataset.highlighted).toBe("hasOwnProperty"));
    const lit = charts[charts.length - 1].opts.series;
    expect(lit[2].width).toBeGreaterThan(lit[1].width!);
    expect(lit[1].stroke).toMatch(/40$/);
    fireEvent.keyDown(screen.getAllByTestId("sens-row")[1], { key: "Enter" });
    await waitFor(() => expect(screen.getByTestId("sens-chart").dataset.highlighted).toBe(""));
  });

  it("Stop sends the run's id to POST /api/runs/{run}/stop; the stopped answer says so, without a result", async () => {
    let answer: (r: Response) => void = () => undefined;
    const sent: { url: string; body?: Record<string, unknown> }[] = [];
    vi.stubGlobal("fetch", (url: string, init: RequestInit = {}) => {
      sent.push({ url, body: init.body ? JSON.parse(String(init.body)) : undefined });
      if (url === "/api/sensitivity") return new Promise<Response>((resolve) => (answer = resolve));
      // The stop: the run in flight answers 422 stopped.
      answer(new Response(JSON.stringify({ detail: [{ code: "stopped", message: "the run was stopped" }] }), { status: 422 }));
      return Promise.resolve(new Response(JSON.stringify({ run: "x", status: "stopping" })));
    });
    const store = new EditorStore(hostileDocument());
    store.set({ seriesNames: ["toString"] });
    render(<SensitivityPanel store={store} />);
    expect((screen.getByTestId("sens-stop") as HTMLButtonElement).disabled).toBe(true);
    fireEvent.click(screen.getByTestId("sens-run"));
    await waitFor(() => expect(screen.getByTestId("sens-section").dataset.status).toBe("running"));
    fireEvent.click(screen.getByTestId("sens-stop"));
    await waitFor(() => expect(screen.getByTestId("sens-section").dataset.status).toBe("stopped"));
    const run = String(sent[0].body!.run);
    expect(sent[1].url).toBe(`/api/runs/${run}/stop`);
    expect(screen.getByTestId("sens-error").textContent).toMatch(/^Stopped/);
    expect(screen.queryByTestId("sens-output")).toBeNull();
  });

  it("runs a Monte Carlo to its end by polling and draws the band, the mean and the nominal run; failures counted", async () => {
    let polls = 0;
    const t = [0, 1, 2];
    mockFetch((c) => {
      if (c.url === "/api/simulate") return { t, series: { toString: [0, 1, 2] } };
      if (c.url === "/api/montecarlo") return { id: "m1", status: "queued", done: 0, total: 20, progress: "/api/montecarlo/m1/progress", created_at: "" };
      polls += 1;
      if (polls < 2) return { id: "m1", status: "running", done: 7, total: 20, progress: "", created_at: "" };
      return {
        id: "m1", status: "done", done: 20, total: 20, progress: "", created_at: "",
        result: {
          t,
          mean: { toString: [0, 1, 2] },
          std: { toString: [0, 0.1, 0.2] },
          quantiles: { toString: { p5: [0, 0.8, 1.6], p50: [0, 1, 2], p95: [0, 1.2, 2.4] } },
          curves: {},
          samples: [],
          failures: [{ parameters: { hasOwnProperty: -1 }, diagnostics: [{ code: "run-failed", message: `bad ${MARKUP}` }] }],
          runs: 19,
        },
      };
    });
    const store = new EditorStore(hostileDocument());
    store.set({ seriesNames: ["toString", "constructor"] });
    render(<SensitivityPanel store={store} />);
    fireEvent.change(screen.getByTestId("mc-add"), { target: { value: "hasOwnProperty" } });
    fireEvent.change(screen.getByTestId("mc-percent-0"), { target: { value: "5" } });
    fireEvent.change(screen.getByTestId("mc-samples"), { target: { value: "20" } });
    fireEvent.click(screen.getByTestId("mc-start"));
    await waitFor(() => expect(screen.getByTestId("mc-section").dataset.status).toBe("done"), { timeout: 5000 });

    const start = calls.find((c) => c.url === "/api/montecarlo")!;
    expect(start.body!.distributions).toEqual([{ parameter: "hasOwnProperty", kind: "normal", std: 5 }]);
    expect(start.body).toMatchObject({ outputs: ["toString"], samples: 20, seed: 0 });
    expect(calls.some((c) => c.url === "/api/montecarlo/m1")).toBe(true);
    expect(screen.getByTestId("mc-progress").dataset.done).toBe("20");
    expect(screen.getByTestId("mc-failures").textContent).toBe(`1 × bad ${MARKUP}`);
    expect(document.querySelector("img, iframe")).toBeNull();

    await waitFor(() => expect(screen.getByTestId("mc-chart").dataset.nominal).toBe("1"));
    const chart = charts[charts.length - 1];
    expect(chart.opts.bands).toEqual([expect.objectContaining({ series: [1, 2] })]);
    expect(chart.opts.series.map((s) => s.label)).toEqual(["t", "5–95 % band (95 %)", "5 %", "mean", "nominal"]);
    expect(chart.data).toEqual([t, [0, 1.2, 2.4], [0, 0.8, 1.6], [0, 1, 2], [0, 1, 2]]);
  });
});
