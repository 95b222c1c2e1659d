import { describe, expect, it, vi } from "vitest";
import { EditorStore } from "../core/store";
import { EngineSync, type EngineClient } from "./sync";
import { addElement, moveElements, setModelParameter } from "../core/commands";
import { library, order } from "../test/fixtures";
import { ApiError } from "./client";

function setup(client: Partial<EngineClient>) {
  const store = new EditorStore();
  store.set({ library, libraryOrder: order });
  const full: EngineClient = {
    analyze: vi.fn(async () => ({ ok: true, causality: {}, diagnostics: [] })),
    simulate: vi.fn(async () => ({ t: [0, 1], series: { x: [1, 2] } })),
    ...client,
  };
  const sync = new EngineSync(store, full, 10);
  const stop = sync.start();
  return { store, sync, client: full, stop };
}

const wait = (ms: number) => new Promise((r) => setTimeout(r, ms));

describe("EngineSync", () => {
  it("analyses once after a burst of edits, not on moves", async () => {
    const { store, client, stop } = setup({});
    store.apply("add", (d) => addElement(d, library, "Se", { x: 0, y: 0 }).doc);
    store.apply("add", (d) => addElement(d, library, "1", { x: 100, y: 0 }).doc);
    await wait(40);
    expect(client.analyze).toHaveBeenCalledTimes(1);
    store.apply("move", (d) => moveElements(d, { Se1: { x: 300, y: 300 } }));
    store.apply("slider", (d) => setModelParameter(d, "K", { value: 1, min: 0, max: 2 }));
    await wait(40);
    // Adding a parameter changes the key once; moving it does not.
    expect(client.analyze).toHaveBeenCalledTimes(2);
    store.apply("slider", (d) => setModelParameter(d, "K", { value: 1.5 }));
    await wait(40);
    expect(client.analyze).toHaveBeenCalledTimes(2);
    expect(store.getState().analysisStatus).toBe("ok");
    stop();
  });

  it("drops an analysis that comes back after the document changed again", async () => {
    const answers: ((a: { ok: boolean; causality: Record<string, string>; diagnostics: never[] }) => void)[] = [];
    const analyze = vi.fn(() => new Promise<{ ok: boolean; causality: Record<string, string>; diagnostics: never[] }>((r) => answers.push(r)));
    const { store, stop } = setup({ analyze });
    store.apply("add", (d) => addElement(d, library, "Se", { x: 0, y: 0 }).doc);
    await wait(30); // the first document's analysis is asked for ...
    expect(analyze).toHaveBeenCalledTimes(1);
    store.apply("add", (d) => addElement(d, library, "1", { x: 100, y: 0 }).doc); // ... then it changes
    answers[0]({ ok: true, causality: { old: "to" }, diagnostics: [] }); // the old answer lands in the pause
    await wait(1);
    expect(store.getState().analysis).toBeNull();
    expect(store.getState().analysisStatus).toBe("pending");
    await wait(30);
    expect(analyze).toHaveBeenCalledTimes(2);
    answers[1]({ ok: true, causality: { b1: "to" }, diagnostics: [] });
    await wait(1);
    expect(store.getState().analysis?.causality).toEqual({ b1: "to" });
    expect(store.getState().analysisStatus).toBe("ok");
    stop();
  });

  it("analyses a document opened again with the same shape (the same library model twice, a revision)", async () => {
    const { store, client, stop } = setup({});
    const doc = addElement(store.getState().doc, library, "Se", { x: 0, y: 0 }).doc;
    store.load(doc);
    await wait(40);
    expect(client.analyze).toHaveBeenCalledTimes(1);
    expect(store.getState().analysisStatus).toBe("ok");
    store.load(structuredClone(doc)); // Open… → the same model: same analysis key, analysis cleared
    expect(store.getState().analysis).toBeNull();
    await wait(40);
    expect(client.analyze).toHaveBeenCalledTimes(2);
    expect(store.getState().analysisStatus).toBe("ok");
    expect(store.getState().analysis?.ok).toBe(true);
    // An ordinary change of derived state afterwards asks for nothing more.
    store.set({ cursorTime: 0.5 });
    await wait(40);
    expect(client.analyze).toHaveBeenCalledTimes(2);
    stop();
  });

  it("shows a refused model's problems as diagnostics", async () => {
    const { store, stop } = setup({
      analyze: vi.fn(async () => {
        throw new ApiError(422, [{ code: "unknown-element-type", message: "element X: no type Q", severity: "error", elements: ["X"] }]);
      }),
    });
    store.apply("add", (d) => addElement(d, library, "Se", { x: 0, y: 0 }).doc);
    await wait(40);
    expect(store.getState().analysis?.diagnostics[0].elements).toEqual(["X"]);
    stop();
  });

  it("collapses simulation requests made while one runs into one more run", async () => {
    let resolve: (() => void) | null = null;
    const simulate = vi.fn(
      () =>
        new Promise<{ t: number[]; series: Record<string, number[]> }>((r) => {
          resolve = () => r({ t: [0], series: {} });
        }),
    );
    const { sync, stop } = setup({ simulate });
    const first = sync.simulate();
    void sync.simulate();
    void sync.simulate();
    void sync.simulate();
    expect(simulate).toHaveBeenCalledTimes(1);
    resolve!();
    await wait(5);
    expect(simulate).toHaveBeenCalledTimes(2);
    resolve!();
    await first;
    expect(simulate).toHaveBeenCalledTimes(2);
    stop();
  });
});

describe("EngineSync with a live channel", () => {
  it("uses the live channel, and falls back to REST when it cannot connect", async () => {
    const { sync, client, store, stop } = setup({});
    const live = { simulate: vi.fn(async () => ({ t: [0, 1], series: { live: [1, 1] } })) };
    sync.live = live;
    await sync.simulate();
    expect(live.simulate).toHaveBeenCalledTimes(1);
    expect(client.simulate).not.toHaveBeenCalled();
    expect(Object.keys(store.getState().result!.series)).toEqual(["live"]);
    sync.live = { simulate: vi.fn(async () => { throw new Error("the live channel could not connect"); }) };
    await sync.simulate();
    expect(client.simulate).toHaveBeenCalledTimes(1);
    expect(sync.live).toBeNull();
    expect(store.getState().simulationStatus).toBe("ok");
    stop();
  });
});

describe("EngineSync partial results", () => {
  it("a slider pull asks only for the plotted signals; a full run learns every name", async () => {
    const simulate = vi.fn(async (_m: unknown, o?: { series?: string[] }) => ({
      t: [0],
      series: o?.series ? Object.fromEntries(o.series.map((s) => [s, [1]])) : { F1: [0], F2: [0], x: [0] },
    }));
    const { sync, store, stop } = setup({ simulate });
    store.apply("plots", (d) => ({ ...d, plots: [{ title: "T", signals: ["F1"] }] }));
    await sync.simulate({ onlyPlotted: true }); // nothing known yet: full
    expect(simulate.mock.calls[0][1]).toEqual({});
    expect(store.getState().seriesNames).toEqual(["F1", "F2", "x"]);
    await sync.simulate({ onlyPlotted: true });
    expect(simulate.mock.calls[1][1]).toEqual({ series: ["F1"] });
    expect(store.getState().result?.partial).toBe(true);
    expect(store.getState().seriesNames).toEqual(["F1", "F2", "x"]);
    stop();
  });
});

describe("EngineSync keeps a shown result up to date", () => {
  it("re-simulates after an edit that analyses fine, once a result is shown", async () => {
    const { sync, store, client, stop } = setup({});
    store.apply("add", (d) => addElement(d, library, "Se", { x: 0, y: 0 }).doc);
    await wait(40);
    expect(client.simulate).not.toHaveBeenCalled(); // nothing shown yet: no run by itself
    await sync.simulate();
    expect(client.simulate).toHaveBeenCalledTimes(1);
    store.apply("edit", (d) => addElement(d, library, "1", { x: 100, y: 0 }).doc);
    await wait(40);
    expect(client.simulate).toHaveBeenCalledTimes(2);
    stop();
  });
});

describe("EngineSync refreshes a stale result", () => {
  it("re-simulates after a parameter value changes without a slider (e.g. undo), not after a move", async () => {
    const { sync, store, client, stop } = setup({});
    store.apply("p", (d) => setModelParameter(d, "K", { value: 1, min: 0, max: 2 }));
    store.apply("add", (d) => addElement(d, library, "Se", { x: 0, y: 0 }).doc);
    await wait(40);
    await sync.simulate();
    const runs = (client.simulate as ReturnType<typeof vi.fn>).mock.calls.length;
    store.apply("move", (d) => moveElements(d, { Se1: { x: 200, y: 200 } }));
    await wait(60);
    expect(client.simulate).toHaveBeenCalledTimes(runs);
    store.apply("p", (d) => setModelParameter(d, "K", { value: 1.5 }));
    await wait(80);
    expect(client.simulate).toHaveBeenCalledTimes(runs + 1);
    await wait(80);
    expect(client.simulate).toHaveBeenCalledTimes(runs + 1); // up to date now: no more runs
    stop();
  });
});
