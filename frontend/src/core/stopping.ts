/**
 * Stopping a run or a study, the pure part: the run ids the editor gives its HTTP runs (so that
 * `POST /api/runs/{run}/stop` can stop them), what the server's answer says about a stop, what
 * is in flight (and so whether the Stop button shows) and the status line after a stop. No
 * React here; ui/StopButton.tsx is the button, api/sync.ts sends the stop.
 */

/** A run id as the server takes it (backend/bondstudio/services/stopping.py): 8-64 of [A-Za-z0-9_-]. */
export const RUN_ID = /^[A-Za-z0-9_-]{8,64}$/;

/**
 * A new run id: 128 random bits as 32 hex digits. An id is a capability (whoever knows it may
 * stop the run), so it comes from the browser's cryptographic random numbers, never a counter.
 */
export function newRunId(random: (bytes: Uint8Array<ArrayBuffer>) => void = (b) => void crypto.getRandomValues(b)): string {
  const bytes = new Uint8Array(16);
  random(bytes);
  return [...bytes].map((b) => b.toString(16).padStart(2, "0")).join("");
}

/** The fields of a server answer (`POST /api/simulate`, the live channel) that tell of a stop. */
export interface StopFields {
  t?: number[];
  partial?: boolean | null;
  stopped_at?: number | null;
}

/**
 * The time a stopped run reached, from the server's answer: `stopped_at`, else its last output
 * time; undefined when the run was not stopped (it ran to its end time).
 */
export function stoppedAtOf(answer: StopFields): number | undefined {
  if (!answer.partial) return undefined;
  if (typeof answer.stopped_at === "number" && Number.isFinite(answer.stopped_at)) return answer.stopped_at;
  const t = answer.t ?? [];
  return t.length > 0 ? t[t.length - 1] : 0;
}

/** A time for the status line: four significant digits, without trailing zeros (0.0253, 12.5, 1.2e-7). */
export function shortTime(t: number): string {
  if (!Number.isFinite(t)) return String(t);
  if (t === 0) return "0";
  return String(Number(t.toPrecision(4)));
}

/** The status line after a stop (plain text: the view renders it as text, never as HTML). */
export function stoppedText(stoppedAt: number): string {
  return `Stopped at t = ${shortTime(stoppedAt)} s (partial result)`;
}

/** The plots' status line: running, stopped (with where), the points of a whole run, or not run yet. */
export function runStatusText(status: string, result: { t: number[]; stoppedAt?: number } | null): string {
  if (status === "pending") return "Simulating…";
  if (status === "error") return "";
  if (!result) return "Not run yet.";
  if (result.stoppedAt !== undefined) return `${stoppedText(result.stoppedAt)} · ${result.t.length} points`;
  return `${result.t.length} points, t = 0…${result.t[result.t.length - 1]} s`;
}

/** What the editor has in flight: a simulation (HTTP or the live channel) and a study (its id). */
export interface InFlight {
  simulating: boolean;
  study: string | null;
}

/** Whether the Stop button shows: something is in flight that a stop can end. */
export function canStop(work: InFlight): boolean {
  return work.simulating || work.study !== null;
}

/** The study statuses during which a study is in flight (its Stop button is enabled). */
export function studyInFlight(status: string): boolean {
  return status === "starting" || status === "queued" || status === "running";
}
