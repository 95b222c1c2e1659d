/**
 * Sensitivities (`POST /api/sensitivity`, backend/bondstudio/api/routers/sensitivity.py) and Monte
 * Carlo studies (`/api/montecarlo`, routers/montecarlo.py, with the progress stream
 * `WS /api/montecarlo/{id}/progress` as a parameter study's). Shapes are the generated API types
 * (schema.gen.ts); errors come back as `ApiError` (api/client.ts).
 */

import type { ModelDocument } from "../core/document";
import type { BandResult, SensitivityAnswer } from "../core/sensitivity";
import type { ProgressMessage } from "../core/study";
import { request as call } from "./client";
import type { components } from "./schema.gen";
import { followStudy } from "./studies";
import type { SimulateAnswer } from "./wire";

type S = components["schemas"];
export type SensitivityResponse = S["SensitivityResponse"];
export type SensitivityRequest = Omit<S["SensitivityRequest"], "model"> & { model: ModelDocument };
export type MonteCarloStatus = S["MonteCarloStatus"];
export type MonteCarloResult = S["MonteCarloResultOut"];
export type MonteCarloRequest = Omit<S["MonteCarloRequest"], "model" | "settings" | "parameters"> & { model: ModelDocument; settings?: S["StudySettingsIn"]; parameters?: Record<string, number> };

export const sensitivityApi = {
  /** The normalised sensitivities; with `run` in the body, `POST /api/runs/{run}/stop` stops it (a 422 `stopped`). */
  run: (body: SensitivityRequest, signal?: AbortSignal) => call<SensitivityResponse>("POST", "/api/sensitivity", body, signal),
  /** The nominal run of a band's outputs: the same document and settings, only those series. */
  nominal: (model: ModelDocument, series: string[], signal?: AbortSignal) => call<SimulateAnswer>("POST", "/api/simulate", { model, series }, signal),
};

export const montecarloApi = {
  start: (body: MonteCarloRequest) => call<MonteCarloStatus>("POST", "/api/montecarlo", body),
  get: (id: string) => call<MonteCarloStatus>("GET", `/api/montecarlo/${encodeURIComponent(id)}`),
  cancel: (id: string) => call<MonteCarloStatus>("DELETE", `/api/montecarlo/${encodeURIComponent(id)}`),
};

/** Follow a Monte Carlo study as a parameter study is followed: its WebSocket, else polling its own route. */
export function followMonteCarlo(study: MonteCarloStatus, onMessage: (m: ProgressMessage<MonteCarloResult>) => void, pollMs = 400): () => void {
  return followStudy<MonteCarloResult>(study, onMessage, pollMs, montecarloApi.get);
}

/** The generated answers read as core's shapes (compile-time checks). */
export const SENSITIVITY_MATCHES: SensitivityResponse extends SensitivityAnswer ? true : never = true;
export const BAND_MATCHES: MonteCarloResult extends BandResult ? true : never = true;
