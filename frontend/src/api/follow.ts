/**
 * Following the teacher live: the WebSocket `/api/classes/{id}/live` (defined in
 * backend/bondstudio/api/routers/follow.py). The class's teacher sends what the editor shows
 * (`open`, `parameters`, `step`, `time`, `end`); its students receive the latest state on
 * connecting, then each change (`live` says who leads). No React here: ui/Follow.tsx drives it.
 */

import type { ModelDocument } from "../core/document";

export interface FollowTeacher {
  id: string;
  name: string;
}

/** What a student's socket receives (each with the server's `seq`). */
export type FollowMessage =
  | { type: "live"; teacher: FollowTeacher; seq: number }
  | { type: "open"; model: ModelDocument; name?: string; model_id?: string; seq: number }
  | { type: "parameters"; values: Record<string, number>; seq: number }
  | { type: "step"; step: number; seq: number }
  | { type: "time"; t: number; seq: number }
  | { type: "end"; seq: number }
  | { type: "taken-over" }
  | { type: "error"; detail: { code: string; message: string; field?: string | null }[] }
  | { type: "pong" };

/** What the teacher's socket sends. */
export type LeadMessage =
  | { type: "open"; model: ModelDocument; name?: string; model_id?: string }
  | { type: "parameters"; values: Record<string, number> }
  | { type: "step"; step: number }
  | { type: "time"; t: number }
  | { type: "end" };

export function followUrl(classId: string, location: Pick<Location, "protocol" | "host"> = window.location): string {
  return `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/api/classes/${encodeURIComponent(classId)}/live`;
}

/**
 * At most one call every `ms` milliseconds, and the last value always goes: a call within the
 * interval is held (a newer one replaces it) and sent when the interval ends.
 */
export class Throttle<T> {
  private last = -Infinity;
  private held: { value: T } | null = null;
  private timer: ReturnType<typeof setTimeout> | null = null;

  constructor(
    private readonly ms: number,
    private readonly send: (value: T) => void,
    private readonly now: () => number = () => performance.now(),
  ) {}

  push(value: T): void {
    const wait = this.last + this.ms - this.now();
    if (wait <= 0 && this.timer === null) {
      this.last = this.now();
      this.send(value);
      return;
    }
    this.held = { value };
    if (this.timer === null) this.timer = setTimeout(() => this.flush(), Math.max(0, wait));
  }

  /** Send the held value now, if any. */
  flush(): void {
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = null;
    const h = this.held;
    this.held = null;
    if (h) {
      this.last = this.now();
      this.send(h.value);
    }
  }

  cancel(): void {
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = null;
    this.held = null;
  }
}

export type ChannelStatus = "connecting" | "open" | "closed";

/**
 * One socket to a class's live session, reconnecting (after 1 s, then up to 10 s) until
 * `close()`; a close the server means (1008: refused, or the teacher's connection taken over)
 * is final and reported with its reason.
 */
export class FollowChannel {
  private ws: WebSocket | null = null;
  private closed = false;
  private retry = 1000;
  private timer: ReturnType<typeof setTimeout> | null = null;
  /** Messages sent (for tests and the curious). */
  sent = 0;

  constructor(
    private readonly url: string,
    private readonly on: {
      message: (m: FollowMessage) => void;
      status?: (s: ChannelStatus, reason?: string) => void;
      /** Each time the socket opens (again): the teacher re-sends what it shows. */
      opened?: () => void;
    },
  ) {
    this.connect();
  }

  private connect(): void {
    this.on.status?.("connecting");
    const ws = new WebSocket(this.url);
    this.ws = ws;
    ws.onopen = () => {
      this.retry = 1000;
      this.on.status?.("open");
      this.on.opened?.();
    };
    ws.onmessage = (ev) => {
      let m: FollowMessage;
      try {
        m = JSON.parse(String(ev.data)) as FollowMessage;
      } catch {
        return;
      }
      if (m.type === "taken-over") this.closed = true;
      this.on.message(m);
    };
    ws.onclose = (ev) => {
      if (this.ws !== ws) return;
      this.ws = null;
      if (ev.code === 1008) this.closed = true;
      if (this.closed) {
        this.on.status?.("closed", ev.reason || undefined);
        return;
      }
      this.on.status?.("connecting");
      this.timer = setTimeout(() => this.connect(), this.retry);
      this.retry = Math.min(10_000, this.retry * 2);
    };
  }

  get isOpen(): boolean {
    return this.ws?.readyState === WebSocket.OPEN;
  }

  send(m: LeadMessage): boolean {
    if (!this.ws || this.ws.readyState !== WebSocket.OPEN) return false;
    this.ws.send(JSON.stringify(m));
    this.sent += 1;
    return true;
  }

  close(): void {
    this.closed = true;
    if (this.timer !== null) clearTimeout(this.timer);
    const ws = this.ws;
    this.ws = null;
    ws?.close(1000);
  }
}
