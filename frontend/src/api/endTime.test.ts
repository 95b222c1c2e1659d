import { describe, expect, it } from "vitest";
import type { Analysis } from "./wire";
import { emptyDocument, type ModelDocument } from "../core/document";
import { EditorStore } from "../core/store";
import { EndTimeChooser, type TimeScalesClient } from "./endTime";

const OK: Analysis = { ok: true, causality: { b1: "to" }, diagnostics: [], states: [{ name: "p_m", kind: "p", element: "m" }] };

/** A client answering each linearisation with the slowest time scale given, counting the calls. */
function client(slowest: number | null) {
  const c = { calls: 0, slowest };
  const api: TimeScalesClient = {
    linearize: () => {
      c.calls++;
      return Promise.resolve({ time_scales: { slowest: c.slowest, fastest: c.slowest } });
    },
  };
  return { c, api };
}

/** Draw a mass `m` with inertance `I` (the analysis key changes with it) and answer its analysis, as api/sync.ts does. */
function draw(store: EditorStore, inertance: number, analysed = true): void {
  store.apply("Draw", (d) => ({ ...d, elements: [{ id: "m", type: "I", parameters: { inertance } }] }));
  store.set({ analysisStatus: "pending" });
  if (analysed) store.set({ analysis: { ...OK }, analysisStatus: "ok" });
}

const settle = () => new Promise((r) => setTimeout(r, 5));

describe("a new model's end time", () => {
  it("is set from the slowest time constant once its analysis is ok, and marked as chosen", async () => {
    const store = new EditorStore();
    const { c, api } = client(4);
    new EndTimeChooser(store, api, 0).start();
    draw(store, 2);
    await settle();
    expect(c.calls).toBe(1);
    expect(store.getState().doc.simulation.t_end).toBe(20);
    expect(store.getState().endTimeChoice).toEqual({ t_end: 20, slowest: 4 });
    expect(store.getState().message?.text).toMatch(/20 s/);
    // the model changes: chosen again from its new time constant
    c.slowest = 0.01;
    draw(store, 0.02);
    await settle();
    expect(store.getState().doc.simulation.t_end).toBe(0.05);
  });

  it("is kept once the user sets it", async () => {
    const store = new EditorStore();
    const { c, api } = client(4);
    new EndTimeChooser(store, api, 0).start();
    store.apply("Set end time", (d) => ({ ...d, simulation: { ...d.simulation, t_end: 3 } }));
    draw(store, 2);
    await settle();
    expect(c.calls).toBe(0);
    expect(store.getState().doc.simulation.t_end).toBe(3);
  });

  it("is never chosen for a model opened with elements (a library model, a saved one)", async () => {
    const store = new EditorStore();
    const { c, api } = client(4);
    new EndTimeChooser(store, api, 0).start();
    const opened: ModelDocument = { ...emptyDocument("Oscillator"), elements: [{ id: "m", type: "I" }] };
    store.load(opened, { saved: { id: "abc", revision: 1 } });
    store.set({ analysis: OK, analysisStatus: "ok" });
    await settle();
    expect(c.calls).toBe(0);
    expect(store.getState().doc.simulation.t_end).toBe(1);
  });

  it("stays as it was when the model has no time scale or the answer is stale", async () => {
    const store = new EditorStore();
    const { c, api } = client(null); // pure integrators only
    new EndTimeChooser(store, api, 0).start();
    draw(store, 2);
    await settle();
    expect(c.calls).toBe(1);
    expect(store.getState().doc.simulation.t_end).toBe(1);
    expect(store.getState().endTimeChoice ?? null).toBeNull();
    // an answer for an older drawing is dropped, and an edit not yet analysed asks nothing
    c.slowest = 4;
    draw(store, 3);
    store.apply("Draw more", (d) => ({ ...d, elements: [...d.elements, { id: "r", type: "R" }] }));
    await settle();
    expect(store.getState().doc.simulation.t_end).toBe(1);
    expect(c.calls).toBe(1);
    draw(store, 4, false);
    await settle();
    expect(c.calls).toBe(1);
    // and an answer that comes back after the model changed is dropped
    const slow: TimeScalesClient = { linearize: () => new Promise((r) => setTimeout(() => r({ time_scales: { slowest: 4 } }), 20)) };
    const store2 = new EditorStore();
    new EndTimeChooser(store2, slow, 0).start();
    draw(store2, 2);
    await settle();
    store2.apply("Draw more", (d) => ({ ...d, elements: [...d.elements, { id: "r", type: "R" }] }));
    await new Promise((r) => setTimeout(r, 40));
    expect(store2.getState().doc.simulation.t_end).toBe(1);
  });
});
