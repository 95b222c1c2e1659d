/**
 * Fitting parameters to measured data (`POST /api/fits`, issue #16), the pure part: the Fit
 * tab's form (parameters with bounds, start and scale; matches of a result series to a data
 * set's column; the window), the request built from it, how the progress stream folds into one
 * state with the cost of every iteration, how a correlation is coloured, and the edit that
 * writes the fitted values into the document. No React here.
 */

import { setModelParameter } from "./commands";
import type { ModelDocument } from "./document";
import { own } from "./keys";
import { FINISHED } from "./study";

/** A parameter of the form: whether it is fitted, its bounds, start and scale. */
export interface FitParameterForm {
  name: string;
  on: boolean;
  min: number;
  max: number;
  start: number;
  log: boolean;
  unit: string;
}

/** A measured column the fit must match, against one of the result's series. */
export interface FitMatchForm {
  series: string;
  column: string;
  weight: number;
}

export interface FitForm {
  dataset: string;
  parameters: FitParameterForm[];
  matches: FitMatchForm[];
  /** The window's ends in s (null: the data's first or last time). */
  t0: number | null;
  t1: number | null;
  maxEvaluations: number;
}

/**
 * A row for each parameter with a number for its value: bounds from its range where it has one,
 * else a decade either side of a positive value (or ±1 about another); log scale where positive
 * bounds span 100x, as the server's default.
 */
export function fitParameterRows(doc: Pick<ModelDocument, "parameters">): FitParameterForm[] {
  const out: FitParameterForm[] = [];
  for (const [name, p] of Object.entries(doc.parameters)) {
    if (typeof p.value !== "number" || !Number.isFinite(p.value)) continue;
    const v = p.value;
    const min = typeof p.min === "number" && Number.isFinite(p.min) ? p.min : v > 0 ? v / 10 : v - 1;
    const max = typeof p.max === "number" && Number.isFinite(p.max) ? p.max : v > 0 ? v * 10 : v + 1;
    out.push({ name, on: false, min, max, start: Math.min(max, Math.max(min, v)), log: min > 0 && max / min >= 100, unit: p.unit ?? "" });
  }
  return out;
}

/** What is wrong with the form, each naming its field; empty when the server will be asked. */
export function fitProblems(form: FitForm, columns: readonly string[], series: readonly string[]): string[] {
  const out: string[] = [];
  const fitted = form.parameters.filter((p) => p.on);
  if (!form.dataset) out.push("data: add a data set in the Data tab first");
  if (fitted.length === 0) out.push("parameters: tick at least one parameter to fit");
  for (const p of fitted) {
    if (!Number.isFinite(p.min) || !Number.isFinite(p.max) || !(p.max > p.min)) out.push(`${p.name}: max must be above min`);
    else if (!(p.start >= p.min && p.start <= p.max)) out.push(`${p.name}: the start must lie within min and max`);
    if (p.log && !(p.min > 0)) out.push(`${p.name}: a log scale needs min > 0`);
  }
  if (form.matches.length === 0) out.push("matches: match at least one series to a measured column");
  form.matches.forEach((m, i) => {
    if (!series.includes(m.series)) out.push(`match ${i + 1}: choose a simulated series`);
    if (!columns.includes(m.column)) out.push(`match ${i + 1}: choose a column of ${form.dataset || "the data set"}`);
    if (!(Number.isFinite(m.weight) && m.weight > 0)) out.push(`match ${i + 1}: the weight must be above 0`);
  });
  if (form.t0 !== null && form.t1 !== null && !(form.t1 > form.t0)) out.push("window: its end must be after its start");
  return out;
}

/** The body of `POST /api/fits`: the fitted parameters, the matches, the window, the budget. */
export function fitRequest(doc: ModelDocument, form: FitForm) {
  return {
    model: doc,
    data: { dataset: form.dataset },
    fit: form.parameters.filter((p) => p.on).map((p) => ({ parameter: p.name, min: p.min, max: p.max, start: p.start, log: p.log })),
    match: form.matches.map((m) => ({ series: m.series, column: m.column, weight: m.weight })),
    window: { ...(form.t0 !== null ? { t0: form.t0 } : {}), ...(form.t1 !== null ? { t1: form.t1 } : {}) },
    settings: { max_evaluations: Math.max(1, Math.round(form.maxEvaluations)) },
  };
}

// -- progress ------------------------------------------------------------------------------------

/** The fitted values and how well the data fix them (`FitResultOut`, read as the panel needs it). */
export interface FitResult {
  parameters: Record<string, number>;
  std: Record<string, number | null>;
  correlation: (number | null)[][];
  cost: number;
  rms: Record<string, number>;
  evaluations: number;
  iterations: number;
  message: string;
  success: boolean;
  identifiability: { kind: string; parameters: string[]; message: string }[];
  curves: { t: number[]; series: Record<string, number[]>; measured: Record<string, number[]> };
}

/** A progress message, a finished one, or a `GET /api/fits/{id}` answer (no `type`). */
export interface FitMessage {
  type?: string;
  id?: string;
  status?: string;
  iteration?: number;
  cost?: number | null;
  evaluations?: number;
  result?: FitResult | null;
  best?: Record<string, number> | null;
  detail?: { message: string; hint?: string | null }[] | null;
}

export interface FitProgress {
  id: string | null;
  status: "idle" | "starting" | "queued" | "running" | "done" | "failed" | "cancelled";
  iteration: number;
  evaluations: number;
  /** The cost at each iteration reported, in order ([iteration, cost]). */
  costs: [number, number][];
  result: FitResult | null;
  best: Record<string, number> | null;
  error: string | null;
}

export const IDLE_FIT: FitProgress = { id: null, status: "idle", iteration: 0, evaluations: 0, costs: [], result: null, best: null, error: null };

/**
 * Fold a message into the state: another fit's are ignored, a finished fit stays finished, the
 * iteration never goes back (a late poll), and each new iteration's cost is kept for the plot.
 */
export function reduceFit(state: FitProgress, m: FitMessage): FitProgress {
  if (m.id !== undefined && state.id !== null && m.id !== state.id) return state;
  if (FINISHED.has(state.status)) return state;
  if (m.type === "error") {
    const text = (m.detail ?? []).map((d) => d.message + (d.hint ? ` (${d.hint})` : "")).join("; ") || "the fit was not found";
    return { ...state, status: "failed", error: text };
  }
  const status = (m.status ?? state.status) as FitProgress["status"];
  const iteration = Math.max(state.iteration, m.iteration ?? 0);
  const last = state.costs[state.costs.length - 1];
  const costs = typeof m.cost === "number" && Number.isFinite(m.cost) && m.iteration !== undefined && m.iteration > 0 && (!last || m.iteration > last[0]) ? [...state.costs, [m.iteration, m.cost] as [number, number]] : state.costs;
  const next: FitProgress = { ...state, id: m.id ?? state.id, status, iteration, evaluations: Math.max(state.evaluations, m.evaluations ?? 0), costs, result: m.result ?? state.result, best: m.best ?? state.best };
  if (status === "failed") next.error = (m.detail ?? []).map((d) => d.message + (d.hint ? ` (${d.hint})` : "")).join("; ") || state.error || "the fit failed";
  return next;
}

/** The background of a correlation's cell: clear at 0, a strong red at |r| = 1 (grey when unknown). */
export function correlationColour(r: number | null | undefined): string {
  if (typeof r !== "number" || !Number.isFinite(r)) return "#e4e4e4";
  const a = Math.min(1, Math.abs(r));
  return `rgba(208, 2, 27, ${(0.08 + 0.62 * a).toFixed(2)})`;
}

/** A fitted value with its standard error: "152.3 ± 0.41" (the error's two digits set the value's). */
export function withStd(value: number, std: number | null | undefined): string {
  if (typeof std !== "number" || !Number.isFinite(std) || std <= 0) return `${Number(value.toPrecision(6))} ± –`;
  const digits = Math.max(0, 1 - Math.floor(Math.log10(std)));
  return digits <= 12 ? `${value.toFixed(digits)} ± ${std.toFixed(digits)}` : `${value.toPrecision(6)} ± ${std.toPrecision(2)}`;
}

/**
 * Write fitted values into the document's parameters (a range that does not hold a value is
 * widened to it, so its slider shows it). Values for parameters the model lacks are left out.
 */
export function acceptFit(doc: ModelDocument, values: Record<string, number>): ModelDocument {
  let out = doc;
  for (const [name, v] of Object.entries(values)) {
    const p = own(doc.parameters, name);
    if (!p || !Number.isFinite(v)) continue;
    const patch: { value: number; min?: number; max?: number } = { value: v };
    if (typeof p.min === "number" && v < p.min) patch.min = v;
    if (typeof p.max === "number" && v > p.max) patch.max = v;
    out = setModelParameter(out, name, patch);
  }
  return out;
}

/** Where the cost plot draws: its points, and ticks at whole decades of the cost (log scale). */
export interface CostPlotGeometry {
  points: [number, number][];
  yTicks: { y: number; label: string }[];
  xTicks: { x: number; label: string }[];
}

/**
 * The cost per iteration on a log scale within a box (`left`..`width`, `top`..`height` less the
 * margins): the decades spanned (at least one) with at most 6 labelled, the iterations evenly.
 */
export function costPlotGeometry(costs: readonly [number, number][], width: number, height: number, margin = { left: 52, right: 10, top: 8, bottom: 26 }): CostPlotGeometry {
  const good = costs.filter(([, c]) => c > 0 && Number.isFinite(c));
  if (good.length === 0) return { points: [], yTicks: [], xTicks: [] };
  const logs = good.map(([, c]) => Math.log10(c));
  let lo = Math.floor(Math.min(...logs));
  let hi = Math.ceil(Math.max(...logs));
  if (hi === lo) [lo, hi] = [lo - 1, hi + 1];
  const its = good.map(([i]) => i);
  const [i0, i1] = [Math.min(...its), Math.max(...its) === Math.min(...its) ? Math.min(...its) + 1 : Math.max(...its)];
  const w = width - margin.left - margin.right;
  const h = height - margin.top - margin.bottom;
  const x = (i: number) => margin.left + ((i - i0) / (i1 - i0)) * w;
  const y = (l: number) => margin.top + ((hi - l) / (hi - lo)) * h;
  const every = Math.max(1, Math.ceil((hi - lo) / 5));
  const yTicks = [];
  for (let d = hi; d >= lo; d -= every) yTicks.push({ y: y(d), label: `1e${d}` });
  const step = Math.max(1, Math.ceil((i1 - i0) / 6));
  const xTicks = [];
  for (let i = i0; i <= i1; i += step) xTicks.push({ x: x(i), label: String(i) });
  return { points: good.map(([i], k) => [x(i), y(logs[k])]), yTicks, xTicks };
}
