/**
 * Parameter studies (POST /api/studies) and the power view (POST /api/power), the pure part:
 * which parameters a study can vary, the grid of an axis (as the server builds it), the colour
 * scale of a heat map, how progress messages fold into one state, and how numbers are shown.
 * No React here.
 */

import type { ModelDocument } from "./document";

/** A parameter a study can vary: a number with a range (min and max) in the document. */
export interface StudyParameter {
  name: string;
  value: number;
  min: number;
  max: number;
  unit: string;
}

/** The parameters of a document that have a numeric value and a finite range (those with sliders). */
export function studyParameters(doc: Pick<ModelDocument, "parameters">): StudyParameter[] {
  const out: StudyParameter[] = [];
  for (const [name, p] of Object.entries(doc.parameters)) {
    const { min, max, value } = p;
    if (typeof value !== "number" || typeof min !== "number" || typeof max !== "number") continue;
    if (!Number.isFinite(min) || !Number.isFinite(max) || !(max > min)) continue;
    out.push({ name, value, min, max, unit: p.unit ?? "" });
  }
  return out;
}

/** One axis of a study, as the panel edits it and the server takes it (`AxisIn` as a range). */
export interface AxisSpec {
  parameter: string;
  start: number;
  stop: number;
  count: number;
  spacing: "linear" | "log";
}

/** A first axis for a parameter: its whole range, `count` points (log spacing when it spans decades). */
export function defaultAxis(p: StudyParameter, count = 5): AxisSpec {
  const log = p.min > 0 && p.max / p.min >= 100;
  return { parameter: p.name, start: p.min, stop: p.max, count, spacing: log ? "log" : "linear" };
}

/** The values of an axis, from start to stop both included (as `AxisIn.grid` on the server). */
export function axisValues(a: Pick<AxisSpec, "start" | "stop" | "count" | "spacing">): number[] {
  const n = Math.floor(a.count);
  if (!(n >= 1)) return [];
  if (n === 1) return [a.start];
  if (a.spacing === "log") {
    const la = Math.log10(a.start);
    const lb = Math.log10(a.stop);
    return Array.from({ length: n }, (_, i) => 10 ** (la + ((lb - la) * i) / (n - 1)));
  }
  return Array.from({ length: n }, (_, i) => a.start + ((a.stop - a.start) * i) / (n - 1));
}

/** Points of the grid of these axes (the product of their counts). */
export function gridSize(axes: Pick<AxisSpec, "count">[]): number {
  return axes.reduce((n, a) => n * Math.max(0, Math.floor(a.count)), axes.length ? 1 : 0);
}

/** What is wrong with an axis, naming its field, or null when the server will take it. */
export function axisProblem(a: AxisSpec, index: number): string | null {
  const at = `axis ${index + 1} (${a.parameter || "no parameter"})`;
  if (!a.parameter) return `${at}: choose a parameter`;
  if (!Number.isFinite(a.start) || !Number.isFinite(a.stop)) return `${at}: start and stop must be numbers`;
  if (!Number.isInteger(a.count) || a.count < 1) return `${at}: the count must be a whole number of at least 1`;
  if (a.spacing === "log" && !(a.start > 0 && a.stop > 0)) return `${at}: log spacing needs start and stop greater than 0`;
  return null;
}

/** The study request's axes: each a range (the server builds the same grid as `axisValues`). */
export function axesForRequest(axes: AxisSpec[]): { parameter: string; start: number; stop: number; count: number; spacing: "linear" | "log" }[] {
  return axes.map((a) => ({ parameter: a.parameter, start: a.start, stop: a.stop, count: a.count, spacing: a.spacing }));
}

// -- progress ------------------------------------------------------------------------------------

export type StudyStatusName = "idle" | "starting" | "queued" | "running" | "done" | "failed" | "cancelled";
export const FINISHED: ReadonlySet<string> = new Set(["done", "failed", "cancelled"]);

/** What the panel knows of a study: its id, status, runs done of total, and its result once finished. */
export interface StudyProgress<R = unknown> {
  id: string | null;
  status: StudyStatusName;
  done: number;
  total: number;
  result: R | null;
  error: string | null;
}

export const IDLE_PROGRESS: StudyProgress<never> = { id: null, status: "idle", done: 0, total: 0, result: null, error: null };

/** A message of the progress stream, or a `GET /api/studies/{id}` answer (which has no `type`). */
export interface ProgressMessage<R = unknown> {
  type?: "progress" | "finished" | "error" | string;
  id?: string;
  status?: string;
  done?: number;
  total?: number;
  result?: R | null;
  detail?: { message: string; hint?: string | null }[] | null;
}

/**
 * Fold one progress message into the state. Messages of another study are ignored; `done` never
 * goes back (a late poll may answer an older count than the stream); a finished study stays
 * finished.
 */
export function reduceProgress<R>(state: StudyProgress<R>, m: ProgressMessage<R>): StudyProgress<R> {
  if (m.id !== undefined && state.id !== null && m.id !== state.id) return state;
  if (FINISHED.has(state.status)) return state;
  if (m.type === "error") {
    const text = (m.detail ?? []).map((d) => d.message + (d.hint ? ` (${d.hint})` : "")).join("; ") || "the study was not found";
    return { ...state, status: "failed", error: text };
  }
  const status = (m.status ?? state.status) as StudyStatusName;
  const total = m.total ?? state.total;
  const done = Math.min(total || Infinity, Math.max(state.done, m.done ?? 0));
  const next: StudyProgress<R> = { ...state, id: m.id ?? state.id, status, done, total, result: m.result ?? state.result };
  if (status === "failed" && m.detail?.length) next.error = m.detail.map((d) => d.message).join("; ");
  return next;
}

/** The fraction of the runs done, 0..1 (1 once finished). */
export function progressFraction(p: Pick<StudyProgress, "done" | "total" | "status">): number {
  if (p.status === "done") return 1;
  return p.total > 0 ? Math.min(1, Math.max(0, p.done / p.total)) : 0;
}

/**
 * Runs that actually ran. The server counts a run it dropped on cancel as done (its future is
 * finished), so a cancelled study's count is taken from its result: the values it has (and its
 * failures, which did run).
 */
export function runsThatRan(p: Pick<StudyProgress, "status" | "done">, result?: { values: (number | null)[]; failures?: unknown[] } | null): number {
  if (p.status !== "cancelled" || !result) return p.done;
  return Math.min(p.done, result.values.filter((v) => v !== null).length + (result.failures?.length ?? 0));
}

// -- results -------------------------------------------------------------------------------------

/** The finite range of some values, or null when none is finite (a flat range is widened a little). */
export function valueRange(values: (number | null | undefined)[]): [number, number] | null {
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of values) {
    if (typeof v !== "number" || !Number.isFinite(v)) continue;
    if (v < lo) lo = v;
    if (v > hi) hi = v;
  }
  if (lo > hi) return null;
  if (lo === hi) {
    const d = lo === 0 ? 1 : Math.abs(lo) * 1e-6;
    return [lo - d, hi + d];
  }
  return [lo, hi];
}

// Viridis, sampled at 9 points (perceptually even, readable in grey, safe for colour blindness).
const VIRIDIS: [number, number, number][] = [
  [68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
  [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37],
];

/** The colour of a fraction 0..1 of the scale (clamped), as [r, g, b]. */
export function scaleColour(x: number): [number, number, number] {
  const t = Math.min(1, Math.max(0, Number.isFinite(x) ? x : 0)) * (VIRIDIS.length - 1);
  const i = Math.min(VIRIDIS.length - 2, Math.floor(t));
  const f = t - i;
  const [a, b] = [VIRIDIS[i], VIRIDIS[i + 1]];
  return [0, 1, 2].map((k) => Math.round(a[k] + (b[k] - a[k]) * f)) as [number, number, number];
}

/** The CSS colour of a value on the range; a missing value (a failed run) is grey. */
export function valueColour(v: number | null | undefined, range: [number, number] | null): string {
  if (typeof v !== "number" || !Number.isFinite(v) || !range) return "#c8c8c8";
  const [r, g, b] = scaleColour((v - range[0]) / (range[1] - range[0]));
  return `rgb(${r}, ${g}, ${b})`;
}

/** The value of a 2-axis result at (i, j): row-major, `values[i * n1 + j]`. */
export function cell(values: (number | null)[], shape: number[], i: number, j: number): number | null {
  const n1 = shape[1] ?? 1;
  return values[i * n1 + j] ?? null;
}

/** Cell edges for values on an axis: midpoints between neighbours, half a step beyond the ends. */
export function cellEdges(values: number[], log = false): number[] {
  const v = log ? values.map(Math.log10) : values;
  if (v.length === 0) return [];
  if (v.length === 1) return [v[0] - 0.5, v[0] + 0.5].map((x) => (log ? 10 ** x : x));
  const edges = [v[0] - (v[1] - v[0]) / 2];
  for (let i = 0; i < v.length - 1; i++) edges.push((v[i] + v[i + 1]) / 2);
  edges.push(v[v.length - 1] + (v[v.length - 1] - v[v.length - 2]) / 2);
  return log ? edges.map((x) => 10 ** x) : edges;
}

/** Whether values are evenly spaced in log10 rather than linearly (so an axis should be drawn log). */
export function looksLog(values: number[]): boolean {
  if (values.length < 3 || values.some((v) => !(v > 0))) return false;
  const d = values.slice(1).map((v, i) => v - values[i]);
  const r = values.slice(1).map((v, i) => v / values[i]);
  const spread = (xs: number[]) => (Math.max(...xs) - Math.min(...xs)) / Math.abs(xs.reduce((s, x) => s + x, 0) / xs.length);
  return spread(r) < 1e-6 && spread(d) > 1e-3;
}

/** A number as a label: short, exponent form when very small or large. */
export function shortNumber(v: number | null | undefined, digits = 3): string {
  if (v === null || v === undefined || !Number.isFinite(v)) return "–";
  if (v === 0) return "0";
  const a = Math.abs(v);
  if (a >= 1e-3 && a < 1e5) return String(Number(v.toPrecision(digits)));
  return v.toExponential(Math.max(0, digits - 2)).replace("e+", "e");
}

// -- the power view ------------------------------------------------------------------------------

export const POWER_ROLES = ["input", "external", "stored", "dissipated"] as const;
export type PowerRole = (typeof POWER_ROLES)[number];

/** What a role means, for the table's header and the plot's legend. */
export const ROLE_LABELS: Record<PowerRole, string> = {
  input: "input (sources)",
  external: "external (outside supply)",
  stored: "stored (rate of change)",
  dissipated: "dissipated (resistors)",
};

/** The balance error, worded: "balance error 2.1e-8 of the input energy" (null: cannot tell). */
export function balanceText(relative: number | null | undefined): string {
  if (relative === null || relative === undefined || !Number.isFinite(relative)) return "balance error: not defined (no energy supplied)";
  const shown = relative === 0 ? "0" : relative.toExponential(1).replace("e+", "e");
  return `balance error ${shown} of the input energy`;
}

/** Whether a balance is good enough (the bar: under 1e-6 of the input energy). */
export function balanceOk(relative: number | null | undefined, tolerance = 1e-6): boolean {
  return typeof relative === "number" && Number.isFinite(relative) && Math.abs(relative) < tolerance;
}

/** Table rows in role order (input, external, stored, dissipated), then by element id. */
export function sortPowerRows<T extends { element: string; role: string }>(rows: T[]): T[] {
  const rank = (r: string) => {
    const i = (POWER_ROLES as readonly string[]).indexOf(r);
    return i < 0 ? POWER_ROLES.length : i;
  };
  return [...rows].sort((a, b) => rank(a.role) - rank(b.role) || a.element.localeCompare(b.element));
}
