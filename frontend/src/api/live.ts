/**
 * The live channel (WebSocket `/api/live`, defined in backend/bondstudio/api/routers/live.py) for
 * slider drags: the model is sent once, then each pull sends only the numeric parameter values,
 * which the server applies as overrides to the last model it got.
 */

import type { ModelDocument } from "../core/document";
import type { SimulateOptions, SimulationResult } from "./wire";
import { problemsOf, ApiError, shareProtocols, simulationResult } from "./client";
import type { LiveChannel } from "./sync";

/** The document without its numeric parameter values: equal keys mean "send parameters only". */
export function liveModelKey(doc: ModelDocument): string {
  const { layout: _l, plots: _p, scene: _s, ...rest } = doc;
  const parameters = Object.fromEntries(
    Object.entries(doc.parameters).map(([k, p]) => [k, typeof p.value === "number" ? { ...p, value: 0 } : p]),
  );
  return JSON.stringify({ ...rest, parameters });
}

/** The numeric parameter values of a document, as overrides. */
export function numericParameters(doc: ModelDocument): Record<string, number> {
  // Built from entries: a parameter named `__proto__` is a key like any other.
  return Object.fromEntries(Object.entries(doc.parameters).flatMap(([k, p]) => (typeof p.value === "number" ? [[k, p.value]] : [])));
}

export class SkippedError extends Error {
  name = "SkippedError";
}

interface Pending {
  resolve: (r: SimulationResult) => void;
  reject: (e: Error) => void;
  sentAt: number;
}

export class LiveSocket implements LiveChannel {
  private ws: WebSocket | null = null;
  private ready: Promise<WebSocket> | null = null;
  private nextId = 1;
  private pending = new Map<number, Pending>();
  private sentKey: string | null = null;
  /** Messages sent with a whole model, and with parameters only (for tests and the curious). */
  readonly counts = { model: 0, parameters: 0 };
  /** Milliseconds from sending each request to its answer arriving, latest last (at most 200). */
  readonly roundTrips: number[] = [];

  constructor(private readonly url: string = LiveSocket.defaultUrl()) {}

  static defaultUrl(): string {
    const { protocol, host } = window.location;
    return `${protocol === "https:" ? "wss" : "ws"}://${host}/api/live`;
  }

  private connect(): Promise<WebSocket> {
    if (this.ready) return this.ready;
    this.ready = new Promise((resolve, reject) => {
      // A share link's holder not signed in offers the link's pass (api/share_pass.py on the server).
      const protocols = shareProtocols();
      const ws = protocols.length > 0 ? new WebSocket(this.url, protocols) : new WebSocket(this.url);
      ws.onopen = () => {
        this.ws = ws;
        resolve(ws);
      };
      ws.onerror = () => reject(new Error("the live channel could not connect"));
      ws.onclose = () => {
        this.ws = null;
        this.ready = null;
        this.sentKey = null;
        for (const p of this.pending.values()) p.reject(new Error("the live channel closed"));
        this.pending.clear();
      };
      ws.onmessage = (ev) => this.onMessage(String(ev.data));
    });
    return this.ready;
  }

  private onMessage(text: string): void {
    let msg: { type: string; id?: number; t?: number[]; series?: Record<string, number[]>; partial?: boolean; stopped_at?: number | null; stats?: Record<string, unknown>; detail?: unknown; skipped?: number[] };
    try {
      msg = JSON.parse(text);
    } catch {
      return;
    }
    for (const id of msg.skipped ?? []) {
      this.pending.get(id)?.reject(new SkippedError("superseded"));
      this.pending.delete(id);
    }
    if (typeof msg.id !== "number") return;
    const p = this.pending.get(msg.id);
    if (!p) return;
    this.pending.delete(msg.id);
    this.roundTrips.push(performance.now() - p.sentAt);
    if (this.roundTrips.length > 200) this.roundTrips.shift();
    if (msg.type === "result") p.resolve(simulationResult({ t: msg.t ?? [], series: msg.series ?? {}, partial: msg.partial, stopped_at: msg.stopped_at, stats: msg.stats }));
    else if (msg.type === "error") {
      this.sentKey = null; // the server may not hold a usable model: send it again next time
      p.reject(new ApiError(422, problemsOf({ detail: msg.detail }, 422)));
    }
  }

  /** Simulate; when the socket is open the request is sent at once, before anything else runs. */
  async simulate(model: ModelDocument, options: SimulateOptions = {}): Promise<SimulationResult> {
    const ws = this.ws && this.ws.readyState === WebSocket.OPEN ? this.ws : await this.connect();
    const id = this.nextId++;
    const key = liveModelKey(model);
    const message: Record<string, unknown> = { type: "simulate", id, ...options };
    if (key !== this.sentKey) {
      message.model = model;
      this.counts.model++;
    } else {
      message.parameters = { ...numericParameters(model), ...(options.parameters ?? {}) };
      this.counts.parameters++;
    }
    this.sentKey = key;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, sentAt: performance.now() });
      ws.send(JSON.stringify(message));
    });
  }

  /**
   * Stop the run in flight on this connection (the Stop button): it answers what it computed so
   * far, marked partial (`stoppedAt`); a request still waiting is dropped (its promise rejects
   * as skipped). Nothing to do when the socket is not open (nothing of ours is running).
   */
  stop(): void {
    if (!this.ws || this.ws.readyState !== WebSocket.OPEN) return;
    this.ws.send(JSON.stringify({ type: "stop", id: this.nextId++ }));
  }

  close(): void {
    this.ws?.close();
  }
}
