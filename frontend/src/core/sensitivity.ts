/**
 * Sensitivities (POST /api/sensitivity) and Monte Carlo bands (/api/montecarlo), the pure part:
 * which parameters and outputs the forms offer, the requests built from them, the ranking table's
 * rows, the curves of a plot (null where the server gives none, so the plot leaves a gap), the
 * band's series and the failures counted by their message. No React here; ui/SensitivityPanel.tsx
 * draws them. Parameter and series names are user text: every lookup by name goes through a Map.
 */

import type { ModelDocument } from "./document";

// -- what the forms offer ------------------------------------------------------------------------

/** A parameter a sensitivity can vary or a Monte Carlo can draw: one the document gives as a number. */
export interface NumericParameter {
  name: string;
  value: number;
  unit: string;
  min: number | null;
  max: number | null;
}

/** The document's parameters given as numbers (an expression has no value to move), in its order. */
export function numericParameters(doc: Pick<ModelDocument, "parameters">): NumericParameter[] {
  const out: NumericParameter[] = [];
  for (const [name, p] of Object.entries(doc.parameters)) {
    if (typeof p.value !== "number" || !Number.isFinite(p.value)) continue;
    const bound = (v: number | null | undefined) => (typeof v === "number" && Number.isFinite(v) ? v : null);
    out.push({ name, value: p.value, unit: p.unit ?? "", min: bound(p.min), max: bound(p.max) });
  }
  return out;
}

/**
 * The series an output can be: the last full result's (as the plots' signal picker lists them),
 * else, before a run, the document's own named signals (observers, then outputs).
 */
export function outputChoices(doc: Pick<ModelDocument, "observers" | "outputs">, seriesNames: string[]): string[] {
  if (seriesNames.length > 0) return seriesNames;
  return [...new Set([...doc.observers.map((o) => o.name), ...Object.keys(doc.outputs)])];
}

/** The first output offered: the document's first named signal the choices have, else the first choice. */
export function defaultOutput(doc: Pick<ModelDocument, "observers" | "outputs">, choices: string[]): string | null {
  const have = new Set(choices);
  const named = [...doc.observers.map((o) => o.name), ...Object.keys(doc.outputs)].find((n) => have.has(n));
  return named ?? choices[0] ?? null;
}

/** The chosen names still offered, in the order chosen (a new model drops those it lacks). */
export function keepChosen(chosen: string[], offered: string[]): string[] {
  const have = new Set(offered);
  return chosen.filter((n) => have.has(n));
}

/** `name` added to or taken out of a choice, the rest in order. */
export function toggled(chosen: string[], name: string, on: boolean): string[] {
  const rest = chosen.filter((n) => n !== name);
  return on ? [...rest, name] : rest;
}

// -- sensitivity ---------------------------------------------------------------------------------

/** The sensitivity form: outputs, parameters varied, the relative step of the central differences. */
export interface SensitivityForm {
  outputs: string[];
  vary: string[];
  step: number;
}

export const DEFAULT_STEP = 1e-3;
/** The server's limits (analyses/sensitivity.py MAX_OUTPUTS, MAX_PARAMETERS). */
export const MAX_SENSITIVITY_OUTPUTS = 8;
export const MAX_SENSITIVITY_PARAMETERS = 24;

/** What keeps the form from running, each naming its field, or none. */
export function sensitivityProblems(form: SensitivityForm): string[] {
  const out: string[] = [];
  if (form.outputs.length === 0) out.push("outputs: choose at least one output");
  if (form.outputs.length > MAX_SENSITIVITY_OUTPUTS) out.push(`outputs: at most ${MAX_SENSITIVITY_OUTPUTS} at once`);
  if (form.vary.length === 0) out.push("parameters: choose at least one parameter to vary");
  if (form.vary.length > MAX_SENSITIVITY_PARAMETERS) out.push(`parameters: at most ${MAX_SENSITIVITY_PARAMETERS} at once`);
  if (!(form.step > 0 && form.step <= 0.1)) out.push("step: a relative step above 0 and at most 0.1");
  return out;
}

/** The body of POST /api/sensitivity: the document as it is (slider values included), the form, the run id for Stop. */
export function sensitivityRequest(model: ModelDocument, form: SensitivityForm, run?: string) {
  return { model, outputs: [...form.outputs], vary: [...form.vary], step: form.step, ...(run ? { run } : {}) };
}

/** The answer's parts the panel reads (api/sensitivity.ts checks the generated type reads so). */
export interface SensitivityAnswer {
  t: number[];
  outputs: string[];
  parameters: string[];
  values: Record<string, number>;
  normalised: Record<string, Record<string, (number | null)[]>>;
  ranking: Record<string, { parameter: string; score: number; peak?: number | null; peak_t?: number | null }[]>;
  notes: { message: string; code?: string }[];
  runs: number;
}

const COLOURS = ["#1f4e9c", "#d0021b", "#2a9d3a", "#c25e00", "#7b2cbf", "#0096c7", "#6b4226", "#e0218a"];

/** The colour of a parameter's curve and bar: by its place in the answer's parameters, so plot and table agree. */
export function parameterColour(index: number): string {
  return COLOURS[((index % COLOURS.length) + COLOURS.length) % COLOURS.length];
}

/** One row of the ranking table. */
export interface RankingRow {
  rank: number;
  parameter: string;
  score: number;
  /** The score over the output's largest score, 0..1: the bar's length. */
  share: number;
  peak: number | null;
  peakT: number | null;
  colour: string;
}

/** The ranking of one output as table rows, most influential first (the server's order). */
export function rankingRows(answer: Pick<SensitivityAnswer, "ranking" | "parameters">, output: string): RankingRow[] {
  const ranked = new Map(Object.entries(answer.ranking)).get(output) ?? [];
  const place = new Map(answer.parameters.map((p, i) => [p, i]));
  const top = Math.max(0, ...ranked.map((r) => (Number.isFinite(r.score) ? Math.abs(r.score) : 0)));
  return ranked.map((r, i) => ({
    rank: i + 1,
    parameter: r.parameter,
    score: r.score,
    share: top > 0 && Number.isFinite(r.score) ? Math.abs(r.score) / top : 0,
    peak: typeof r.peak === "number" ? r.peak : null,
    peakT: typeof r.peak_t === "number" ? r.peak_t : null,
    colour: parameterColour(place.get(r.parameter) ?? i),
  }));
}

/** A plot's data: the times, then one series per parameter (null where not given: a gap). */
export interface Curves {
  labels: string[];
  colours: string[];
  data: [number[], ...(number | null)[][]];
}

/** The normalised sensitivities of one output, one curve per varied parameter in the answer's order. */
export function sensitivityCurves(answer: Pick<SensitivityAnswer, "t" | "parameters" | "normalised">, output: string): Curves {
  const byParameter = new Map(Object.entries(new Map(Object.entries(answer.normalised)).get(output) ?? {}));
  const labels: string[] = [];
  const colours: string[] = [];
  const series: (number | null)[][] = [];
  answer.parameters.forEach((p, i) => {
    const ys = byParameter.get(p);
    if (!ys) return;
    labels.push(p);
    colours.push(parameterColour(i));
    series.push(answer.t.map((_, k) => (typeof ys[k] === "number" && Number.isFinite(ys[k]) ? ys[k] : null)));
  });
  return { labels, colours, data: [answer.t, ...series] };
}

// -- Monte Carlo ---------------------------------------------------------------------------------

/** How a parameter is drawn, as the form edits it: normal (a std, or ± per cent of its value) or uniform (min, max). */
export interface DistributionForm {
  parameter: string;
  kind: "normal" | "uniform";
  spread: "percent" | "std";
  percent: number;
  std: number;
  min: number;
  max: number;
}

/** A first distribution for a parameter: normal, ± 10 % (a std of a tenth of its value); uniform over the same ± 10 %. */
export function defaultDistribution(p: NumericParameter, percent = 10): DistributionForm {
  const d = Math.abs(p.value) * (percent / 100);
  return { parameter: p.name, kind: "normal", spread: "percent", percent, std: d || 1, min: p.value - (d || 1), max: p.value + (d || 1) };
}

/** The standard deviation a normal distribution form means, for a parameter of this value. */
export function stdOf(d: DistributionForm, value: number): number {
  return d.spread === "percent" ? (Math.abs(value) * d.percent) / 100 : d.std;
}

/** What is wrong with a distribution, naming its field, or null. */
export function distributionProblem(d: DistributionForm, value: number | undefined): string | null {
  const at = `distribution of ${d.parameter}`;
  if (value === undefined) return `${at}: the model has no numeric parameter of this name`;
  if (d.kind === "normal") {
    if (d.spread === "percent" && !(d.percent > 0 && Number.isFinite(d.percent))) return `${at}: the ± per cent must be above 0`;
    if (d.spread === "percent" && value === 0) return `${at}: ± per cent of a value of 0 is 0: give a standard deviation instead`;
    if (d.spread === "std" && !(d.std > 0 && Number.isFinite(d.std))) return `${at}: the standard deviation must be above 0`;
    return null;
  }
  if (!Number.isFinite(d.min) || !Number.isFinite(d.max) || !(d.max > d.min)) return `${at}: min must be below max`;
  return null;
}

/** One distribution as the server takes it (`DistributionIn`): a normal's mean is the parameter's value. */
export function distributionIn(d: DistributionForm, value: number): { parameter: string; kind: "normal" | "uniform"; std?: number; min?: number; max?: number } {
  if (d.kind === "normal") return { parameter: d.parameter, kind: "normal", std: stdOf(d, value) };
  return { parameter: d.parameter, kind: "uniform", min: d.min, max: d.max };
}

/** The Monte Carlo form: the distributions drawn, the outputs summarised, how many samples, the seed. */
export interface MonteCarloForm {
  distributions: DistributionForm[];
  outputs: string[];
  samples: number;
  seed: number;
}

export const DEFAULT_SAMPLES = 100;
/** The server's limits (analyses/montecarlo.py MAX_SAMPLES, MAX_OUTPUTS). */
export const MAX_SAMPLES = 2000;
export const MAX_BAND_OUTPUTS = 8;

/** What keeps the form from starting, each naming its field, or none. */
export function monteCarloProblems(form: MonteCarloForm, params: NumericParameter[]): string[] {
  const values = new Map(params.map((p) => [p.name, p.value]));
  const out: string[] = [];
  if (form.distributions.length === 0) out.push("distributions: give at least one parameter a distribution");
  for (const d of form.distributions) {
    const p = distributionProblem(d, values.get(d.parameter));
    if (p) out.push(p);
  }
  if (form.outputs.length === 0) out.push("outputs: choose at least one output");
  if (form.outputs.length > MAX_BAND_OUTPUTS) out.push(`outputs: at most ${MAX_BAND_OUTPUTS} at once`);
  if (!Number.isInteger(form.samples) || form.samples < 1 || form.samples > MAX_SAMPLES) out.push(`samples: a whole number from 1 to ${MAX_SAMPLES}`);
  if (!Number.isInteger(form.seed) || form.seed < 0) out.push("seed: a whole number of 0 or more");
  return out;
}

/** The body of POST /api/montecarlo (the document as it is: its slider values are the means). */
export function monteCarloRequest(model: ModelDocument, form: MonteCarloForm, params: NumericParameter[]) {
  const values = new Map(params.map((p) => [p.name, p.value]));
  return {
    model,
    distributions: form.distributions.map((d) => distributionIn(d, values.get(d.parameter) ?? 0)),
    outputs: [...form.outputs],
    samples: form.samples,
    seed: form.seed,
  };
}

/** The band's parts the panel reads. */
export interface BandResult {
  t: number[];
  mean: Record<string, (number | null)[]>;
  quantiles: Record<string, Record<string, (number | null)[]>>;
  failures: Record<string, unknown>[];
  runs: number;
}

/** A band plot's data: t, then the 95 % and 5 % edges (filled between), the mean, and the nominal run when known. */
export interface BandSeries {
  data: [number[], ...(number | null)[][]];
  hasNominal: boolean;
}

/** `ys` given at times `ts` read at times `t` (linear between samples, null outside them or across a gap). */
export function onGrid(t: number[], ts: number[], ys: (number | null)[]): (number | null)[] {
  let j = 0;
  return t.map((x) => {
    if (ts.length === 0 || x < ts[0] || x > ts[ts.length - 1]) return null;
    while (j < ts.length - 2 && ts[j + 1] < x) j++;
    while (j > 0 && ts[j] > x) j--;
    const k = Math.min(j + 1, ts.length - 1);
    const [t0, t1] = [ts[j], ts[k]];
    const [y0, y1] = [ys[j] ?? null, ys[k] ?? null];
    if (x === t0) return y0;
    if (x === t1) return y1;
    if (y0 === null || y1 === null) return null;
    return y0 + ((y1 - y0) * (x - t0)) / (t1 - t0);
  });
}

/** The band of one output: p95 and p5 (the band's edges), the mean, and the nominal run read on the band's times. */
export function bandSeries(result: BandResult, output: string, nominal?: { t: number[]; y: (number | null)[] } | null): BandSeries {
  const q = new Map(Object.entries(new Map(Object.entries(result.quantiles)).get(output) ?? {}));
  const mean = new Map(Object.entries(result.mean)).get(output) ?? [];
  const fill = (ys: (number | null)[] | undefined) => result.t.map((_, k) => (typeof ys?.[k] === "number" && Number.isFinite(ys[k]) ? ys[k] : null));
  const data: [number[], ...(number | null)[][]] = [result.t, fill(q.get("p95")), fill(q.get("p5")), fill(mean)];
  if (nominal) data.push(fill(onGrid(result.t, nominal.t, nominal.y)));
  return { data, hasNominal: !!nominal };
}

/** The failed runs counted by what went wrong, most frequent first: "3 × the step size became too small". */
export function failureSummary(failures: Record<string, unknown>[]): { message: string; count: number }[] {
  const counts = new Map<string, number>();
  for (const f of failures) {
    const diagnostics = Array.isArray(f.diagnostics) ? (f.diagnostics as unknown[]) : [];
    const first = diagnostics.find((d): d is { message: unknown } => typeof d === "object" && d !== null && "message" in d);
    const message = first ? String(first.message) : "the run failed";
    counts.set(message, (counts.get(message) ?? 0) + 1);
  }
  return [...counts].map(([message, count]) => ({ message, count })).sort((a, b) => b.count - a.count || a.message.localeCompare(b.message));
}
