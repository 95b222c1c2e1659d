/**
 * Measured data and fits (issue #16): `POST /api/datasets/parse` (a CSV's text read as a data
 * set, or a 422 naming the row and column), and `/api/fits` with the progress stream
 * `WS /api/fits/{id}/progress` (backend/bondstudio/api/routers/datasets.py and fits.py). Shapes
 * are the generated API types (schema.gen.ts).
 */

import type { Dataset } from "../core/datasets";
import type { FitMessage } from "../core/fit";
import type { ModelDocument } from "../core/document";
import { request as call } from "./client";
import type { components } from "./schema.gen";
import { progressUrl } from "./studies";

type S = components["schemas"];
export type DatasetParseRequest = S["DatasetParseRequest"];
export type FitStatus = S["FitStatus"];
export type FitRequest = Omit<S["FitRequest"], "model"> & { model: ModelDocument };

// The editor's Dataset is the one the server answers.
export const readsDataset = (d: S["Dataset"]): Dataset => d;

export const fitsApi = {
  parseDataset: (body: Partial<DatasetParseRequest> & Pick<DatasetParseRequest, "csv" | "name">) => call<Dataset>("POST", "/api/datasets/parse", body),
  start: (body: FitRequest) => call<FitStatus>("POST", "/api/fits", body),
  get: (id: string) => call<FitStatus>("GET", `/api/fits/${encodeURIComponent(id)}`),
  cancel: (id: string) => call<FitStatus>("DELETE", `/api/fits/${encodeURIComponent(id)}`),
};

/**
 * Follow a fit: every message goes to `onMessage` until the finished one. Without a WebSocket
 * (or if it drops before the end) the fit is polled instead. Returns a function that stops.
 */
export function followFit(fit: Pick<FitStatus, "id" | "progress">, onMessage: (m: FitMessage) => void, pollMs = 400): () => void {
  let stopped = false;
  let finished = false;
  let timer: ReturnType<typeof setTimeout> | null = null;
  let ws: WebSocket | null = null;
  const deliver = (m: FitMessage) => {
    if (stopped) return;
    if (m.type === "finished" || m.type === "error" || ["done", "failed", "cancelled"].includes(m.status ?? "")) finished = true;
    onMessage(m);
  };
  const poll = () => {
    if (stopped || finished) return;
    fitsApi.get(fit.id).then(
      (s) => {
        deliver(s as FitMessage);
        if (!finished) timer = setTimeout(poll, pollMs);
      },
      () => !stopped && (timer = setTimeout(poll, pollMs * 2)),
    );
  };
  if (typeof WebSocket === "undefined") poll();
  else {
    ws = new WebSocket(progressUrl(fit.progress));
    ws.onmessage = (e) => {
      try {
        deliver(JSON.parse(String(e.data)) as FitMessage);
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
