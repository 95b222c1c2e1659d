import { afterEach, beforeEach, describe, expect, it, vi } from "vitest";
import type { EngineSync } from "../api/sync";
import { emptyDocument, type ModelDocument } from "../core/document";
import { serializeDocument } from "../core/convert";
import { stepLink } from "../core/following";
import { EditorStore } from "../core/store";
import { FollowController, MOVE_MS } from "./Follow";

/** A WebSocket the test drives: what the editor sent, and messages from the "server". */
class FakeSocket {
  static made: FakeSocket[] = [];
  static readonly OPEN = 1;
  readyState = 0;
  sent: Record<string, unknown>[] = [];
  onopen: (() => void) | null = null;
  onmessage: ((ev: { data: string }) => void) | null = null;
  onclose: ((ev: { code: number; reason: string }) => void) | null = null;
  constructor(readonly url: string) {
    FakeSocket.made.push(this);
  }
  open() {
    this.readyState = 1;
    this.onopen?.();
  }
  receive(m: object) {
    this.onmessage?.({ data: JSON.stringify(m) });
  }
  send(text: string) {
    this.sent.push(JSON.parse(text) as Record<string, unknown>);
  }
  close() {
    this.readyState = 3;
    this.onclose?.({ code: 1000, reason: "" });
  }
}

function model(k = 1): ModelDocument {
  return { ...emptyDocument("Spring <b>1</b>"), parameters: { k: { value: k, min: 0, max: 10 }, c: { value: 2 } } };
}

function setup() {
  const store = new EditorStore();
  const sync = { runWhenAnalysed: vi.fn(), simulate: vi.fn(async () => undefined) };
  const controller = new FollowController();
  controller.attach(store, sync as unknown as EngineSync);
  return { store, sync, controller };
}

beforeEach(() => {
  FakeSocket.made = [];
  vi.stubGlobal("WebSocket", FakeSocket);
  vi.stubGlobal("window", { location: { protocol: "http:", host: "lan:8000" } });
  stepLink.follow(null);
});
afterEach(() => {
  vi.unstubAllGlobals();
  vi.useRealTimers();
});

describe("following the teacher", () => {
  it("opens the teacher's model read-only and applies the teacher's moves", () => {
    const { store, sync, controller } = setup();
    controller.follow("c1", "Dynamics");
    const ws = FakeSocket.made[0];
    expect(ws.url).toBe("ws://lan:8000/api/classes/c1/live");
    ws.open();
    expect(controller.state).toMatchObject({ mode: "follow", status: "open", teacher: null });
    ws.receive({ type: "live", teacher: { id: "t", name: "Ms <i>T</i>" }, seq: 1 });
    ws.receive({ type: "open", model: JSON.parse(serializeDocument(model())), seq: 2 });
    expect(store.getState().doc.name).toBe("Spring <b>1</b>");
    expect(store.getState().readOnly).toBe(true);
    expect(sync.runWhenAnalysed).toHaveBeenCalledTimes(1);

    // the teacher's values are tuning; names the model has not are not added (nor __proto__)
    ws.receive({ type: "parameters", values: { k: 7.5, c: 3, nope: 1, ["__proto__"]: 5 }, seq: 3 });
    const p = store.getState().doc.parameters;
    expect(p.k.value).toBe(7.5);
    expect(p.c.value).toBe(3);
    expect(Object.keys(p).sort()).toEqual(["c", "k"]);
    ws.receive({ type: "step", step: 4, seq: 4 });
    expect(stepLink.remote).toBe(4);
    ws.receive({ type: "time", t: 1.25, seq: 5 });
    expect(store.getState().cursorTime).toBe(1.25);
    expect(controller.state).toMatchObject({ teacher: { name: "Ms <i>T</i>" }, ended: false });
    ws.receive({ type: "end", seq: 6 });
    expect(controller.state).toMatchObject({ ended: true });
    expect(stepLink.remote).toBeNull();
    expect(ws.sent).toEqual([]); // a student sends nothing
  });

  it("a private copy is editable and follows no more", () => {
    const { store, controller } = setup();
    controller.follow("c1");
    const ws = FakeSocket.made[0];
    ws.open();
    ws.receive({ type: "live", teacher: { id: "t", name: "T" }, seq: 1 });
    ws.receive({ type: "open", model: JSON.parse(serializeDocument(model())), seq: 2 });
    controller.takePrivateCopy();
    expect(controller.state.mode).toBe("off");
    expect(ws.readyState).toBe(3);
    expect(store.getState().readOnly).toBe(false);
    expect(store.getState().saved).toBeNull();
    ws.receive({ type: "parameters", values: { k: 9 }, seq: 3 }); // (a late message on the closed socket)
    expect(store.getState().doc.parameters.k.value).toBe(1);
  });

  it("the teacher sends the whole state on connecting, then slider moves at most 20 a second, the last always", () => {
    vi.useFakeTimers();
    const { store, controller } = setup();
    store.load(model(), {});
    stepLink.show(2);
    controller.lead("c1", "Dynamics");
    const ws = FakeSocket.made[0];
    ws.open();
    expect(ws.sent.map((m) => m.type)).toEqual(["open", "parameters", "step"]);
    expect(ws.sent[1]).toEqual({ type: "parameters", values: { k: 1, c: 2 } });
    expect(ws.sent[2]).toEqual({ type: "step", step: 2 });
    ws.sent = [];
    for (let i = 1; i <= 20; i++) {
      store.apply("Set k", (d) => ({ ...d, parameters: { ...d.parameters, k: { ...d.parameters.k, value: i / 4 } } }));
      vi.advanceTimersByTime(5); // a drag: a move every 5 ms, 100 ms in all
    }
    vi.advanceTimersByTime(MOVE_MS);
    const moves = ws.sent.filter((m) => m.type === "parameters");
    expect(moves.length).toBeLessThanOrEqual(4);
    expect(moves[moves.length - 1]).toEqual({ type: "parameters", values: { k: 5, c: 2 } });
    expect(ws.sent.filter((m) => m.type === "open")).toEqual([]); // (a value is not a new model)
    controller.leave();
    expect(ws.sent[ws.sent.length - 1]).toEqual({ type: "end" });
  });

  it("the teacher bar's error clears on the next message that goes out", () => {
    vi.useFakeTimers();
    const { store, controller } = setup();
    store.load(model(), {});
    controller.lead("c1", "Dynamics");
    const ws = FakeSocket.made[0];
    ws.open();
    ws.receive({ type: "error", detail: [{ code: "too-many", message: "more than 80 messages a second" }] });
    expect(controller.getState()).toMatchObject({ mode: "lead", error: "more than 80 messages a second" });
    vi.advanceTimersByTime(MOVE_MS); // (not by itself: only a send clears it)
    expect(controller.getState()).toMatchObject({ error: "more than 80 messages a second" });
    store.apply("Set k", (d) => ({ ...d, parameters: { ...d.parameters, k: { ...d.parameters.k, value: 3 } } }));
    vi.advanceTimersByTime(MOVE_MS);
    expect(ws.sent[ws.sent.length - 1]).toEqual({ type: "parameters", values: { k: 3, c: 2 } });
    const state = controller.getState();
    expect(state.mode).toBe("lead");
    expect(state.mode === "lead" ? state.error : "?").toBeUndefined();
    controller.leave();
  });
});
