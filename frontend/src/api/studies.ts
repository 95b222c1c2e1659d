/**
 * The power view (`POST /api/power`) and parameter studies (`/api/studies`, with the progress
 * stream `WS /api/studies/{id}/progress`), defined in backend/bondstudio/api/routers/power.py and
 * study.py. Shapes are the generated API types (schema.gen.ts).
 */

import type { ModelDocument } from "../core/document";
import type { ProgressMessage } from "../core/study";
import { request as call } from "./client";
import type { components } from "./schema.gen";

type S = components["schemas"];
export type PowerView = S["PowerResponse"];
export type PowerRow = S["PowerRow"];
export type PowerTotals = S["PowerTotals"];
export type MeasureInfo = S["MeasureInfo"];
export type MeasureKind = MeasureInfo["kind"];
export type StudyStatus = S["StudyStatus"];
export type StudyResult = S["StudyResultOut"];
export type StudyRequest = Omit<S["StudyRequest"], "model"> & { model: ModelDocument };

export const studiesApi = {
  power: (model: ModelDocument, options: { parameters?: Record<string, number>; t_end?: number; points?: number } = {}, signal?: AbortSignal) =>
    call<PowerView>("POST", "/api/power", { model, ...options }, signal),
  measures: () => call<MeasureInfo[]>("GET", "/api/studies/measures"),
  start: (body: StudyRequest) => call<StudyStatus>("POST", "/api/studies", body),
  get: (id: string) => call<StudyStatus>("GET", `/api/studies/${encodeURIComponent(id)}`),
  cancel: (id: string) => call<StudyStatus>("DELETE", `/api/studies/${encodeURIComponent(id)}`),
};

/** The WebSocket address of a study's progress stream (the server answers it as a path). */
export function progressUrl(path: string, location: Pick<Location, "protocol" | "host"> = window.location): string {
  if (/^wss?:\/\//.test(path)) return path;
  return `${location.protocol === "https:" ? "wss:" : "ws:"}//${location.host}${path.startsWith("/") ? "" : "/"}${path}`;
}

/**
 * Follow a study: every progress message goes to `onMessage` until the finished one. Without a
 * WebSocket (or if it drops before the end) the study is polled instead. Returns a function that
 * stops following. `get` reads the study when polling (a Monte Carlo study is read under its own route).
 */
export function followStudy<R = StudyResult>(study: Pick<StudyStatus, "id" | "progress">, onMessage: (m: ProgressMessage<R>) => void, pollMs = 400, get: (id: string) => Promise<unknown> = studiesApi.get): () => void {
  let stopped = false;
  let finished = false;
  let timer: ReturnType<typeof setTimeout> | null = null;
  let ws: WebSocket | null = null;
  const deliver = (m: ProgressMessage<R>) => {
    if (stopped) return;
    if (m.type === "finished" || m.type === "error" || ["done", "failed", "cancelled"].includes(m.status ?? "")) finished = true;
    onMessage(m);
  };
  const poll = () => {
    if (stopped || finished) return;
    get(study.id).then(
      (s) => {
        deliver(s as ProgressMessage<R>);
        if (!finished) timer = setTimeout(poll, pollMs);
      },
      () => !stopped && (timer = setTimeout(poll, pollMs * 2)),
    );
  };
  if (typeof WebSocket === "undefined") poll();
  else {
    ws = new WebSocket(progressUrl(study.progress));
    ws.onmessage = (e) => {
      try {
        deliver(JSON.parse(String(e.data)) as ProgressMessage<R>);
      } catch {
        /* not a message of ours */
      }
    };
    ws.onclose = () => {
      if (!finished) poll();
    };
  }
  return () => {
    stopped = true;
    if (timer) clearTimeout(timer);
    if (ws && ws.readyState <= 1) ws.close();
  };
}
