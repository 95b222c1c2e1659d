// @vitest-environment jsdom
/**
 * A model whose names are `__proto__`, `constructor`, `toString`, `hasOwnProperty`, `valueOf`
 * (elements, bonds, parameters, observers, outputs, plot signals) and whose free text is markup:
 * the panels render it, each plot shows its series, the canvas places every element, and no
 * markup becomes an element.
 */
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
import { toEdges, toNodes } from "../canvas/flowModel";
import { EditorStore } from "../core/store";
import { library, order } from "../test/fixtures";
import { hostileDocument, hostileResult, MARKUP } from "../test/hostile";
import { Inspector } from "./Inspector";
import { Parameters } from "./Parameters";
import { Plots } from "./Plots";
import { Signals } from "./Signals";

afterEach(() => {
  cleanup();
  charts.length = 0;
});

function store(): EditorStore {
  const s = new EditorStore();
  s.set({ library, libraryOrder: order });
  s.load(hostileDocument());
  s.set({ result: hostileResult(), simulationStatus: "ok" });
  return s;
}

/** No markup of the model became an element: no image, frame or script anywhere in the page. */
function assertNoMarkup(): void {
  expect(document.querySelectorAll("img, iframe, script, svg[onload]")).toHaveLength(0);
}

describe("a model named like Object.prototype", () => {
  it("plots every signal the result has, and lists the ones it lacks", () => {
    render(<Plots store={store()} onRun={async () => {}} />);
    const chart = screen.getByTestId("chart-0");
    expect(chart.dataset.signals).toBe("constructor,toString,__proto__.p,constructor.q");
    // Series named for people with their (markup) units: uPlot writes a label as text, never as HTML.
    expect(charts[0].series.map((s) => s.label)).toEqual(["t", `constructor [${MARKUP}]`, `toString [${MARKUP}]`, "__proto__ momentum", "constructor displacement"]);
    expect(charts[0].data.slice(1)).toEqual([[0, 3, 6], [0, 2, 4], [0, 0, 0], [0, 1, 2]]);
    expect(chart.textContent).toContain("Not in the result: __proto__, hasOwnProperty, valueOf");
    assertNoMarkup();
  });

  it("lists its parameters, observers and outputs, with their units as text", () => {
    const s = store();
    render(
      <>
        <Parameters store={s} onTune={() => {}} />
        <Signals store={s} />
      </>,
    );
    for (const name of ["__proto__", "hasOwnProperty", "isPrototypeOf", "valueOf"]) expect(screen.getByTestId(`parameter-${name}`)).toBeTruthy();
    expect(screen.getByTestId("observer-toString")).toBeTruthy();
    expect(screen.getByTestId("parameters").textContent).toContain("<img src=x");
    expect(screen.getByTestId("signals").textContent).toContain("Observers and outputs (3)");
    assertNoMarkup();
  });

  it("inspects an element and a bond named like Object.prototype", () => {
    const s = store();
    s.set({ selection: { elements: ["constructor"], bonds: [] } });
    const { unmount } = render(<Inspector store={s} />);
    expect(screen.getByTestId("inspector").dataset.element).toBe("constructor");
    unmount();
    s.set({ selection: { elements: [], bonds: ["__proto__b"] } });
    render(<Inspector store={s} />);
    expect(screen.getByTestId("inspector").dataset.bond).toBe("__proto__b");
    assertNoMarkup();
  });

  it("draws every element at a finite place and every bond with its stroke", () => {
    const s = store();
    const doc = s.getState().doc;
    const analysis = { ok: true, causality: { __proto__b: "to", constructor_b: "to", toString_b: "from", valueOf_b: "from" } as Record<string, string>, diagnostics: [] };
    const nodes = toNodes(doc, { elements: [], bonds: [] }, analysis, {}, library);
    expect(nodes.map((n) => n.id)).toEqual(["toString", "hasOwnProperty", "__proto__", "constructor", "valueOf"]);
    for (const n of nodes) expect(Number.isFinite(n.position.x) && Number.isFinite(n.position.y), n.id).toBe(true);
    expect(nodes.every((n) => n.measured === undefined)).toBe(true);
    const edges = toEdges(doc, { elements: [], bonds: [] }, analysis);
    expect(edges.map((e) => e.data?.stroke)).toEqual(["to", "to", "from", "from"]);
    expect(toEdges(doc, { elements: [], bonds: [] }, { ok: true, causality: {}, diagnostics: [] }).map((e) => e.data?.stroke)).toEqual([null, null, null, null]);
  });
});
