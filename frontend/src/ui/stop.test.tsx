// @vitest-environment jsdom
/**
 * The Stop button (issue #15): the pure part (run ids, what an answer says of a stop, the status
 * line), EngineSync's stop over REST and the live channel, and the button beside Run: shown while
 * a run or a study is in flight, stopping both, and the partial result's status as text.
 */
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
// jsdom draws no canvas: a stand-in chart that records how many points it was given.
vi.mock("uplot", () => ({
  default: class {
    bbox = { height: 0 };
    constructor(_opts: unknown, data: number[][], el: HTMLElement) {
      const c = document.createElement("canvas");
      c.dataset.points = String(data[0]?.length ?? 0);
      el.appendChild(c);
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
import { simulationResult } from "../api/client";
import { LiveSocket } from "../api/live";
import { EngineSync, type EngineClient } from "../api/sync";
import type { SimulationResult } from "../api/wire";
import { addElement } from "../core/commands";
import { emptyDocument } from "../core/document";
import { canStop, newRunId, RUN_ID, runStatusText, shortTime, stoppedAtOf, stoppedText, studyInFlight } from "../core/stopping";
import { EditorStore } from "../core/store";
import { library, order } from "../test/fixtures";
import { Plots } from "./Plots";
import { stopWork } from "./StopButton";

afterEach(() => {
  cleanup();
  vi.unstubAllGlobals();
});

describe("stopping, the pure part", () => {
  it("makes run ids of 128 random bits that the server takes, a new one each time", () => {
    const ids = new Set(Array.from({ length: 200 }, () => newRunId()));
    expect(ids.size).toBe(200);
    for (const id of ids) {
      expect(id).toMatch(RUN_ID);
      expect(id).toHaveLength(32);
    }
    // The bytes are the random source's, as hex: all zeros and all ones are 32 digits each.
    expect(newRunId((b) => b.fill(0))).toBe("0".repeat(32));
    expect(newRunId((b) => b.fill(255))).toBe("f".repeat(32));
  });

  it("reads a stop from the server's answer: stopped_at, else the last output time; none for a whole run", () => {
    expect(stoppedAtOf({ t: [0, 0.1], partial: true, stopped_at: 0.1234 })).toBe(0.1234);
    expect(stoppedAtOf({ t: [0, 0.1, 0.2], partial: true, stopped_at: null })).toBe(0.2);
    expect(stoppedAtOf({ t: [], partial: true })).toBe(0);
    expect(stoppedAtOf({ t: [0, 1], partial: false, stopped_at: null })).toBeUndefined();
    expect(stoppedAtOf({ t: [0, 1] })).toBeUndefined();
    const kept = simulationResult({ t: [0, 0.5], series: { x: [1, 2] }, partial: true, stopped_at: 0.61 });
    expect(kept).toEqual({ t: [0, 0.5], series: { x: [1, 2] }, stoppedAt: 0.61 });
    expect(simulationResult({ t: [0, 1], series: {}, partial: false, stopped_at: null })).toEqual({ t: [0, 1], series: {} });
  });

  it("says where a run stopped, in four significant digits", () => {
    expect(shortTime(0.025312)).toBe("0.02531");
    expect(shortTime(12.5)).toBe("12.5");
    expect(shortTime(0)).toBe("0");
    expect(shortTime(1.23456e-7)).toBe("1.235e-7");
    expect(stoppedText(0.0253)).toBe("Stopped at t = 0.0253 s (partial result)");
    expect(runStatusText("ok", { t: [0, 0.01, 0.02], stoppedAt: 0.0253 })).toBe("Stopped at t = 0.0253 s (partial result) · 3 points");
    expect(runStatusText("ok", { t: [0, 1, 2] })).toBe("3 points, t = 0…2 s");
    expect(runStatusText("pending", { t: [0], stoppedAt: 0 })).toBe("Simulating…");
    expect(runStatusText("idle", null)).toBe("Not run yet.");
  });

  it("can stop while a run or a study is in flight, and only then", () => {
    expect(canStop({ simulating: false, study: null })).toBe(false);
    expect(canStop({ simulating: true, study: null })).toBe(true);
    expect(canStop({ simulating: false, study: "s1" })).toBe(true);
    expect(["starting", "queued", "running"].every(studyInFlight)).toBe(true);
    expect(["idle", "done", "failed", "cancelled"].some(studyInFlight)).toBe(false);
  });
});

/** A promise with its resolve at hand. */
function deferred<T>() {
  let resolve!: (v: T) => void;
  const promise = new Promise<T>((r) => (resolve = r));
  return { promise, resolve };
}

function storeWithModel(): EditorStore {
  const store = new EditorStore();
  store.set({ library, libraryOrder: order });
  store.apply("add", (d) => addElement(d, library, "Se", { x: 0, y: 0 }).doc);
  return store;
}

describe("EngineSync.stop", () => {
  it("over REST stops the run by the id its request carried and shows the partial answer", async () => {
    const answer = deferred<SimulationResult>();
    const simulate = vi.fn((..._args: unknown[]) => answer.promise);
    const stopRun = vi.fn(async () => ({ run: "", status: "stopping" }));
    const client: EngineClient = { analyze: vi.fn(async () => ({ ok: true, causality: {}, diagnostics: [] })), simulate, stopRun };
    const store = storeWithModel();
    const sync = new EngineSync(store, client, 10);
    const running = sync.simulate();
    expect(store.getState().simulationStatus).toBe("pending");
    void sync.simulate(); // asked for meanwhile: dropped by the stop, not run after it
    sync.stop();
    const run = simulate.mock.calls[0][3] as string;
    expect(run).toMatch(RUN_ID);
    expect(stopRun).toHaveBeenCalledWith(run);
    answer.resolve({ t: [0, 0.1], series: { x: [0, 1] }, stoppedAt: 0.15 });
    await running;
    expect(simulate).toHaveBeenCalledTimes(1);
    expect(store.getState().simulationStatus).toBe("ok");
    expect(store.getState().result?.stoppedAt).toBe(0.15);
    expect(store.getState().result?.t).toEqual([0, 0.1]);
    // The next run has an id of its own, and nothing to stop once it is done.
    simulate.mockImplementationOnce(async () => ({ t: [0, 1, 2], series: { x: [0, 1, 2] } }));
    await sync.simulate();
    expect(simulate.mock.calls[1][3]).not.toBe(run);
    expect(store.getState().result?.stoppedAt).toBeUndefined();
    sync.stop();
    expect(stopRun).toHaveBeenCalledTimes(1);
  });

  it("over the live channel sends its stop; a stop before any step leaves the last result and says so", async () => {
    const store = storeWithModel();
    const sync = new EngineSync(store, { analyze: vi.fn(), simulate: vi.fn() } as unknown as EngineClient, 10);
    const { ApiError } = await import("../api/client");
    let fail!: (e: Error) => void;
    const live = { simulate: vi.fn(() => new Promise<SimulationResult>((_r, reject) => (fail = reject))), stop: vi.fn() };
    sync.live = live;
    store.set({ result: { t: [0, 1], series: { x: [1, 1] } }, simulationStatus: "ok" });
    const running = sync.simulate();
    sync.stop();
    expect(live.stop).toHaveBeenCalledTimes(1);
    fail(new ApiError(422, [{ code: "stopped", severity: "error", message: "the simulation was stopped before it computed anything" }]));
    await running;
    expect(store.getState().simulationStatus).toBe("ok");
    expect(store.getState().result?.t).toEqual([0, 1]);
    expect(store.getState().message?.text).toMatch(/Stopped before/);
  });
});

describe("LiveSocket.stop", () => {
  it("sends the channel's stop message and resolves the run with where it stopped", async () => {
    const sockets: FakeSocket[] = [];
    class FakeSocket {
      static OPEN = 1;
      readyState = 1;
      sent: string[] = [];
      onopen: (() => void) | null = null;
      onmessage: ((e: { data: string }) => void) | null = null;
      onclose: (() => void) | null = null;
      onerror: (() => void) | null = null;
      constructor() {
        sockets.push(this);
        setTimeout(() => this.onopen?.(), 0);
      }
      send(text: string) {
        this.sent.push(text);
      }
      close() {}
    }
    vi.stubGlobal("WebSocket", FakeSocket);
    const live = new LiveSocket("ws://test/api/live");
    const result = live.simulate(emptyDocument("m"), {});
    await waitFor(() => expect(sockets[0]?.sent).toHaveLength(1));
    const asked = JSON.parse(sockets[0].sent[0]);
    live.stop();
    expect(JSON.parse(sockets[0].sent[1])).toMatchObject({ type: "stop" });
    sockets[0].onmessage?.({ data: JSON.stringify({ type: "stopping", id: 99, run: asked.id, skipped: [] }) });
    sockets[0].onmessage?.({ data: JSON.stringify({ type: "result", id: asked.id, t: [0, 0.5], series: { x: [0, 1] }, partial: true, stopped_at: 0.55, skipped: [] }) });
    expect(await result).toEqual({ t: [0, 0.5], series: { x: [0, 1] }, stoppedAt: 0.55 });
  });
});

describe("the Stop button beside Run", () => {
  beforeEach(() => vi.stubGlobal("fetch", vi.fn(async () => new Response(JSON.stringify({ id: "s1", status: "cancelled" }), { status: 200 }))));

  it("shows while a run is in flight, stops it, and the status then tells where, as text", async () => {
    const store = new EditorStore({ ...emptyDocument("m"), elements: [{ id: "Se1", type: "Se" }], plots: [{ title: "Effort", signals: ["Se1.e"] }] });
    const onStop = vi.fn();
    render(<Plots store={store} onRun={async () => {}} onStop={onStop} />);
    expect(screen.queryByTestId("run-stop")).toBeNull();
    act(() => store.set({ simulationStatus: "pending" }));
    const stop = screen.getByTestId("run-stop") as HTMLButtonElement;
    expect(stop.disabled).toBe(false);
    expect(stop.tagName).toBe("BUTTON"); // reachable with Tab, pressed with Enter or Space
    fireEvent.click(stop);
    expect(onStop).toHaveBeenCalledTimes(1);
    expect(document.activeElement).toBe(screen.getByTestId("run")); // the keyboard stays by Run
    act(() => store.set({ simulationStatus: "ok", result: { t: [0, 0.01, 0.02], series: { "Se1.e": [0, 1, 2] }, stoppedAt: 0.0253 } }));
    expect(screen.queryByTestId("run-stop")).toBeNull();
    const status = screen.getByTestId("simulation-status");
    expect(status.textContent).toContain("Stopped at t = 0.0253 s (partial result)");
    expect(status.querySelector("*")).toBeNull(); // text only
    expect(status.dataset.stoppedAt).toBe("0.0253");
    // The plot draws the partial series: three points.
    await waitFor(() => expect(document.querySelector("canvas")?.getAttribute("data-points")).toBe("3"));
  });

  it("shows while a study is in flight, and stops the study and the run alike", async () => {
    const store = new EditorStore({ ...emptyDocument("m"), elements: [{ id: "Se1", type: "Se" }] });
    const sync = { stop: vi.fn() };
    render(<Plots store={store} onRun={async () => {}} onStop={() => stopWork(store, sync)} />);
    act(() => store.set({ studyInFlight: "s1" }));
    fireEvent.click(screen.getByTestId("run-stop"));
    expect(sync.stop).toHaveBeenCalledTimes(1);
    const fetched = (globalThis.fetch as unknown as { mock: { calls: [string, RequestInit][] } }).mock.calls;
    await waitFor(() => expect(fetched.some(([url, init]) => url === "/api/studies/s1" && init.method === "DELETE")).toBe(true));
    act(() => store.set({ studyInFlight: null }));
    expect(screen.queryByTestId("run-stop")).toBeNull();
  });
});
