/**
 * The frequency domain's calls (issue #14): `POST /api/linearize` (the linearised model about an
 * operating point: A, B, C, D, eigenvalues, modes and the frequency responses; defined in
 * backend/bondstudio/api/routers/linearize.py) and `POST /api/viewer/{session}/mode`, which
 * plays one mode in the 3D view (the links oscillating in the mode's shape; defined in
 * backend/bondstudio/api/routers/viewer.py). Errors come back as `ApiError` (api/client.ts).
 */

import type { ModelDocument } from "../core/document";
import type { Complex, LinearizeOptions, Linearization, OperatingPoint } from "../core/frequency";
import { request } from "./client";
import type { components } from "./schema.gen";
import type { ViewerState } from "./wire";

/** The mode to play: its eigenvalue and shape (from the answer), about the same operating point. */
export interface ModePlayback {
  parameters?: Record<string, number>;
  at: OperatingPoint;
  /** The operating point's state as the linearisation answered it (`at.state`): an equilibrium's too. */
  state?: Record<string, number>;
  eigenvalue: Complex;
  shape: Record<string, Complex>;
  /** The largest excursion of any state, as a fraction of its scale (see viewer/modes.py). */
  amplitude: number;
  periods?: number;
}

export const frequencyApi = {
  /** The linearised model, its modes and the responses of `outputs` to `inputs`. */
  linearize: (model: ModelDocument, options: LinearizeOptions, signal?: AbortSignal) =>
    request<Linearization>("POST", "/api/linearize", { model, ...options }, signal),
  /** Play a mode in the session's 3D view (loops until the next result is shown). */
  playMode: (session: string, model: ModelDocument, mode: ModePlayback, signal?: AbortSignal) =>
    request<ViewerState>("POST", `/api/viewer/${encodeURIComponent(session)}/mode`, { model, ...mode }, signal),
};

/** The generated answer of `POST /api/linearize` reads as core's Linearization (a compile-time check). */
type Generated = components["schemas"]["LinearizeResponse"];
export const LINEARIZATION_MATCHES: Generated extends Linearization ? true : never = true;
