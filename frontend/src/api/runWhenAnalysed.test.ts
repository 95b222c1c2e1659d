/**
 * A model opened from a share link, the library, the tour or a reload runs at once
 * (EngineSync.runWhenAnalysed): one simulation after its first analysis without errors, none
 * before, and none for a model opened the ordinary way.
 */
import { describe, expect, it, vi } from "vitest";
import { addElement } from "../core/commands";
import { EditorStore } from "../core/store";
import { library, order } from "../test/fixtures";
import { EngineSync, type EngineClient } from "./sync";

const wait = (ms: number) => new Promise((r) => setTimeout(r, ms));

function setup(oks: boolean[]) {
  const store = new EditorStore();
  store.set({ library, libraryOrder: order });
  let call = 0;
  const client: EngineClient = {
    analyze: vi.fn(async () => ({ ok: oks[Math.min(call++, oks.length - 1)], causality: {}, diagnostics: [] })),
    simulate: vi.fn(async () => ({ t: [0, 1], series: { x: [1, 2] } })),
  };
  const sync = new EngineSync(store, client, 5);
  return { store, sync, client, stop: sync.start() };
}

const model = (n: number) => {
  let doc = new EditorStore().getState().doc;
  for (let i = 0; i < n; i++) doc = addElement(doc, library, "Se", { x: 100 * i, y: 0 }).doc;
  return doc;
};

describe("runWhenAnalysed", () => {
  it("simulates once, after the first analysis without errors", async () => {
    const { store, sync, client, stop } = setup([true]);
    store.load(model(1));
    sync.runWhenAnalysed();
    await wait(60);
    expect(client.analyze).toHaveBeenCalledTimes(1);
    expect(client.simulate).toHaveBeenCalledTimes(1);
    expect(store.getState().result?.t).toEqual([0, 1]);
    expect(sync.autoSimulate).toBe(false);
    stop();
  });

  it("waits for an analysis without errors", async () => {
    const { store, sync, client, stop } = setup([false, true]);
    store.load(model(1));
    sync.runWhenAnalysed();
    await wait(60);
    expect(client.simulate).not.toHaveBeenCalled();
    store.apply("add", (d) => addElement(d, library, "Se", { x: 300, y: 0 }).doc);
    await wait(60);
    expect(client.analyze).toHaveBeenCalledTimes(2);
    expect(client.simulate).toHaveBeenCalledTimes(1);
    stop();
  });

  it("does not run a model opened without it", async () => {
    const { store, client, stop } = setup([true]);
    store.load(model(2));
    await wait(60);
    expect(client.analyze).toHaveBeenCalledTimes(1);
    expect(client.simulate).not.toHaveBeenCalled();
    stop();
  });
});
