// @vitest-environment jsdom
/**
 * Measured data in the editor (issue #16): the Data tab lists a model's data sets with their
 * units and source as text, a 422 from the parse endpoint is shown as its message beside the
 * input, a measured column is drawn over the result on one merged time axis, and its residual
 * is the simulated series at the measured times minus the measurement. Names, units and the
 * server's messages are markup here: none of it becomes an element.
 */
import { cleanup, fireEvent, render, screen, waitFor } from "@testing-library/react";
import { afterEach, describe, expect, it, vi } from "vitest";

vi.hoisted(() => {
  if (!("ResizeObserver" in window)) {
    (window as unknown as { ResizeObserver: unknown }).ResizeObserver = class {
      observe() {}
      disconnect() {}
    };
  }
});
// jsdom draws no canvas: a stand-in chart that keeps what it was given.
const charts: { series: { label?: string }[]; data: unknown[][] }[] = [];
vi.mock("uplot", () => ({
  default: class {
    bbox = { height: 0 };
    constructor(opts: { series: { label?: string }[] }, data: unknown[][], el: HTMLElement) {
      charts.push({ series: opts.series, data });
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
import type { Dataset } from "../core/datasets";
import { own } from "../core/keys";
import { EditorStore } from "../core/store";
import { library, order } from "../test/fixtures";
import { hostileDocument, hostileResult, MARKUP } from "../test/hostile";
import { DataPanel } from "./DataPanel";
import { Plots } from "./Plots";

afterEach(() => {
  cleanup();
  charts.length = 0;
  vi.unstubAllGlobals();
});

const NAME = "__defineGetter__";
const DATA: Dataset = { source: `lab ${MARKUP}`, time: [0.25, 0.5], columns: { constructor: { unit: MARKUP, values: [7, 8] } } };

function store(signals?: string[]): EditorStore {
  const s = new EditorStore();
  s.set({ library, libraryOrder: order });
  const doc = hostileDocument();
  s.load({ ...doc, datasets: JSON.parse(JSON.stringify({ [NAME]: DATA })) as Record<string, Dataset>, plots: signals ? [{ title: "p", signals }] : doc.plots });
  s.set({ result: hostileResult(), simulationStatus: "ok" });
  return s;
}

function assertNoMarkup(): void {
  expect(document.querySelectorAll("img, iframe, script, svg[onload]")).toHaveLength(0);
}

describe("the Data tab", () => {
  it("lists a data set named like Object.prototype with its units and source as text; Remove is undoable", () => {
    const s = store();
    render(<DataPanel store={s} />);
    const row = screen.getByTestId("dataset-row");
    expect(row.dataset.name).toBe(NAME);
    expect(row.dataset.rows).toBe("2");
    expect(row.textContent).toContain(`constructor [${MARKUP}]`);
    expect(row.textContent).toContain(`lab ${MARKUP}`);
    assertNoMarkup();
    fireEvent.click(screen.getByTestId(`dataset-remove-${NAME}`));
    expect(s.getState().doc.datasets).toEqual({});
    s.undo();
    expect(Object.keys(s.getState().doc.datasets ?? {})).toEqual([NAME]);
  });

  it("shows the parse endpoint's 422 (row and column) beside the input, as text", async () => {
    const message = `row 3, column 'x': '${MARKUP}' is not a number`;
    const fetch = vi.fn(async () => new Response(JSON.stringify({ detail: [{ code: "not-a-number", message, field: "csv" }] }), { status: 422 }));
    vi.stubGlobal("fetch", fetch);
    const s = store();
    render(<DataPanel store={s} />);
    fireEvent.change(screen.getByTestId("data-text"), { target: { value: `t, x [m]\n0, 1\n0.1, ${MARKUP}\n` } });
    fireEvent.change(screen.getByTestId("data-name"), { target: { value: "run" } });
    // The header's columns are offered as the time column, with their units.
    expect([...screen.getByTestId("data-time").querySelectorAll("option")].map((o) => o.textContent)).toEqual(["t", "x [m]"]);
    fireEvent.click(screen.getByTestId("data-add"));
    await waitFor(() => expect(screen.getByTestId("data-error").textContent).toBe(message));
    const body = JSON.parse(String((fetch.mock.calls[0] as unknown as [string, RequestInit])[1].body)) as Record<string, unknown>;
    expect(body).toMatchObject({ name: "run", time: "t" });
    expect(Object.keys(s.getState().doc.datasets ?? {})).toEqual([NAME]); // nothing added
    assertNoMarkup();
  });

  it("adds the data set the server read as one undoable edit", async () => {
    const read: Dataset = { source: "run.csv", time: [0, 1], columns: { x: { unit: "m", values: [1, 2] } }, interpolation: "linear", outside: "hold" };
    vi.stubGlobal("fetch", vi.fn(async () => new Response(JSON.stringify(read), { status: 200 })));
    const s = store();
    render(<DataPanel store={s} />);
    fireEvent.change(screen.getByTestId("data-text"), { target: { value: "t, x [m]\n0, 1\n1, 2\n" } });
    fireEvent.change(screen.getByTestId("data-name"), { target: { value: "run" } });
    fireEvent.click(screen.getByTestId("data-add"));
    await waitFor(() => expect(screen.getAllByTestId("dataset-row")).toHaveLength(2));
    expect(s.getState().doc.datasets?.run).toEqual(read);
    s.undo();
    expect(Object.keys(s.getState().doc.datasets ?? {})).toEqual([NAME]);
  });
});

describe("the measured overlay", () => {
  it("draws a measured column over the result on one merged time axis, its unit as a label", () => {
    render(<Plots store={store(["constructor", `${NAME}.constructor`])} onRun={async () => {}} />);
    const chart = screen.getByTestId("chart-0");
    expect(chart.dataset.signals).toBe("constructor");
    expect(chart.dataset.measured).toBe(`${NAME}.constructor`);
    expect(chart.textContent).not.toContain("Not in the result");
    expect(charts[0].series.map((x) => x.label)).toEqual(["t", `constructor [${MARKUP}]`, `${NAME}.constructor [${MARKUP}] (measured)`]);
    // The result at 0, 0.5, 1 (constructor: 0, 3, 6); the data at 0.25 and 0.5.
    expect(charts[0].data).toEqual([[0, 0.25, 0.5, 1], [0, null, 3, 6], [null, 7, 8, null]]);
    assertNoMarkup();
  });

  it("plots the residual against the series chosen: simulated at the data's times minus measured", () => {
    render(<Plots store={store(["constructor", `${NAME}.constructor`])} onRun={async () => {}} />);
    fireEvent.change(screen.getByTestId("compare-0"), { target: { value: "constructor" } });
    const res = screen.getByTestId("residual-0");
    // constructor is 0, 3, 6 at 0, 0.5, 1: 1.5 at 0.25 and 3 at 0.5, less 7 and 8.
    expect(JSON.parse(res.dataset.values ?? "")).toEqual([1.5 - 7, 3 - 8]);
    expect(Number(res.dataset.rms)).toBeCloseTo(Math.sqrt((5.5 ** 2 + 5 ** 2) / 2), 12);
    expect(charts.at(-1)?.data).toEqual([[0.25, 0.5], [1.5 - 7, 3 - 8]]);
  });
});

describe("the Fit tab", () => {
  // As the server's JSON reads: __proto__ an own key (an object literal would set the prototype).
  const RESULT = {
    parameters: JSON.parse('{"__proto__": 2.5, "hasOwnProperty": 120}') as Record<string, number>,
    std: JSON.parse('{"__proto__": 0.01, "hasOwnProperty": null}') as Record<string, number | null>,
    correlation: [[1, -0.95], [-0.95, 1]],
    cost: 1e-9,
    rms: {},
    evaluations: 9,
    iterations: 3,
    message: `done ${MARKUP}`,
    success: true,
    identifiability: [{ kind: "correlated", parameters: ["__proto__", "hasOwnProperty"], message: `fixed only together ${MARKUP}` }],
    curves: { t: [0.25, 0.5], series: { constructor: [7.1, 7.9] }, measured: { constructor: [7, 8] } },
  };

  async function fitted(): Promise<{ s: EditorStore; bodies: unknown[] }> {
    vi.stubGlobal("WebSocket", undefined); // followed by polling
    const bodies: unknown[] = [];
    vi.stubGlobal(
      "fetch",
      vi.fn(async (...call: [string, RequestInit]) => {
        const init = call[1];
        if (init.method === "POST") {
          bodies.push(JSON.parse(String(init.body)));
          return new Response(JSON.stringify({ id: "f1", status: "queued", iteration: 0, evaluations: 0, progress: "/api/fits/f1/progress" }), { status: 202 });
        }
        return new Response(JSON.stringify(JSON.parse(JSON.stringify({ id: "f1", status: "done", iteration: 3, cost: 1e-9, evaluations: 9, result: RESULT }))), { status: 200 });
      }),
    );
    const s = store();
    s.set({ seriesNames: ["constructor", "toString"] });
    const { FitPanel } = await import("./FitPanel");
    render(<FitPanel store={s} />);
    fireEvent.click(screen.getByTestId("fit-on-__proto__"));
    fireEvent.click(screen.getByTestId("fit-on-hasOwnProperty"));
    fireEvent.click(screen.getByTestId("fit-start"));
    await waitFor(() => expect(screen.getByTestId("fit-panel").dataset.status).toBe("done"));
    return { s, bodies };
  }

  it("sends the fit built from the form and shows its result, names and messages as text", async () => {
    const { bodies } = await fitted();
    expect(bodies[0]).toMatchObject({
      data: { dataset: NAME },
      fit: [{ parameter: "__proto__", min: 0.1, max: 10, start: 1, log: true }, { parameter: "hasOwnProperty", min: 1, max: 1000, start: 100, log: true }],
      match: [{ series: "constructor", column: "constructor", weight: 1 }],
    });
    const rows = screen.getAllByTestId("fit-value");
    expect(rows.map((r) => [r.dataset.parameter, r.dataset.value])).toEqual([["__proto__", "2.5"], ["hasOwnProperty", "120"]]);
    expect(rows[0].textContent).toContain("2.500 ± 0.010");
    const cells = [...screen.getByTestId("fit-correlation").querySelectorAll("td")].map((c) => c.dataset.r);
    expect(cells).toEqual(["1", "-0.95", "-0.95", "1"]);
    expect(screen.getByTestId("fit-notes").textContent).toBe(`fixed only together ${MARKUP}`);
    expect(screen.getByTestId("fit-message").textContent).toContain(`done ${MARKUP}`);
    expect(screen.getByTestId("fit-curve").dataset.points).toBe("2");
    assertNoMarkup();
  });

  it("Accept writes the fitted values in one undoable edit; Discard leaves the model alone", async () => {
    const { s } = await fitted();
    const before = s.getState().doc;
    fireEvent.click(screen.getByTestId("fit-discard"));
    expect(s.getState().doc).toBe(before);
    expect(screen.queryByTestId("fit-result")).toBeNull();
    cleanup();
    const again = await fitted();
    fireEvent.click(screen.getByTestId("fit-accept"));
    await waitFor(() => expect(own(again.s.getState().doc.parameters, "hasOwnProperty")?.value).toBe(120));
    expect(own(again.s.getState().doc.parameters, "__proto__")?.value).toBe(2.5);
    expect(again.s.getState().message?.text ?? "").toMatch(/not saved on the server yet/);
    again.s.undo();
    expect(own(again.s.getState().doc.parameters, "hasOwnProperty")?.value).toBe(100);
  });
});
