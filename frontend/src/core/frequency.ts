/**
 * The frequency domain of a model, as the Frequency tab shows it (issue #14): the answer of
 * `POST /api/linearize` read for people. Pure: decibels, hertz and rad/s, the default input (the
 * first source) and output (the first state, else the first output), the Bode curves of a
 * response, and the storage elements that take part in a mode (from its participation, or its
 * shape when the answer has none). State names are the engine's: `<ELEMENT>.p` for an inertia's
 * momentum, `<ELEMENT>.q` for a compliance's displacement; an observer's state is its own name
 * and names no element.
 */

import type { ModelDocument } from "./document";
import { dict, own } from "./keys";

/** A complex number as the engine writes it: `[re, im]`. */
export type Complex = [number, number];

/** One mode of the linearised model: its eigenvalue, natural frequency (rad/s), damping ratio and shape. */
export interface FrequencyMode {
  eigenvalue: Complex;
  frequency: number;
  /** -Re/|l|; null for an eigenvalue 0 (a free body, a pure integrator). */
  damping: number | null;
  shape: Record<string, Complex>;
  participation?: Record<string, number>;
}

/** The frequency response of one output to one input: absolute magnitude, phase in degrees. */
export interface FrequencyResponse {
  input: string;
  output: string;
  magnitude: (number | null)[];
  phase: (number | null)[];
  poles: Complex[];
  zeros: Complex[];
  gain: number | null;
}

/** The answer of `POST /api/linearize` (the fields the tab reads). */
export interface Linearization {
  states: string[];
  /** The operating point: its time and the state there, by name. */
  at?: { t: number; state: Record<string, number> };
  eigenvalues: Complex[];
  modes: FrequencyMode[];
  /** The frequency grid in rad/s. */
  frequency: number[];
  responses: FrequencyResponse[];
  notes?: unknown[];
  time_scales?: unknown;
  A?: number[][];
  B?: number[][];
  C?: number[][];
  D?: number[][];
}

/** The operating point: the state at a time of the run, or an equilibrium. */
export type OperatingPoint = { t: number } | "equilibrium";

/** A magnitude in decibels, `20 log10 |G|`; null for a zero, negative or missing magnitude. */
export function decibels(magnitude: number | null | undefined): number | null {
  if (magnitude === null || magnitude === undefined || !(magnitude > 0) || !Number.isFinite(magnitude)) return null;
  return 20 * Math.log10(magnitude);
}

/** rad/s to Hz. */
export function hertz(radPerSecond: number): number {
  return radPerSecond / (2 * Math.PI);
}

/** Hz to rad/s. */
export function radPerSecond(hz: number): number {
  return hz * 2 * Math.PI;
}

const SOURCE_TYPES = new Set(["Se", "Sf"]);

/** The sources of a document (its Se and Sf elements), in document order: what can be an input. */
export function sourceIds(doc: ModelDocument): string[] {
  return doc.elements.filter((e) => SOURCE_TYPES.has(e.type)).map((e) => e.id);
}

/** The input the tab starts with: the first source, or null when the model has none. */
export function defaultInput(doc: ModelDocument): string | null {
  return sourceIds(doc)[0] ?? null;
}

/** The series an output can be: the states, then the named outputs (the document's order). */
export function outputChoices(doc: ModelDocument, states: readonly string[]): string[] {
  return [...new Set([...states, ...Object.keys(doc.outputs ?? {})])];
}

/** The output the tab starts with: the first state, else the first named output, else null. */
export function defaultOutput(doc: ModelDocument, states: readonly string[]): string | null {
  return outputChoices(doc, states)[0] ?? null;
}

/** The choice kept when it is still offered, else the default. */
export function keepChoice(current: string | null, offered: readonly string[], fallback: string | null): string | null {
  return current !== null && offered.includes(current) ? current : fallback;
}

/** The element a state belongs to: `JA.p` -> `JA`, `Ks1.q` -> `Ks1`; null for an observer's state. */
export function stateElement(state: string): string | null {
  const m = /^(.+)\.(p|q)$/.exec(state);
  return m ? m[1] : null;
}

/** |z| of a complex number. */
export function modulus(z: Complex): number {
  return Math.hypot(z[0], z[1]);
}

/**
 * How much each state takes part in a mode, scaled so the largest is 1: the answer's
 * participation when it has one, else the modulus of the shape's entries.
 */
export function modeWeights(mode: FrequencyMode): Record<string, number> {
  const raw = mode.participation ? Object.entries(mode.participation).map(([s, p]) => [s, Math.abs(p)] as const) : Object.entries(mode.shape).map(([s, v]) => [s, modulus(v)] as const);
  const top = Math.max(0, ...raw.map(([, w]) => (Number.isFinite(w) ? w : 0)));
  return dict(raw.map(([s, w]) => [s, top > 0 && Number.isFinite(w) ? w / top : 0]));
}

/** The states that take part in a mode (weight at least `threshold` of the largest), largest first. */
export function modeStates(mode: FrequencyMode, threshold = 0.1): string[] {
  const w = modeWeights(mode);
  return Object.keys(w)
    .filter((s) => (own(w, s) ?? 0) >= threshold)
    .sort((a, b) => (own(w, b) ?? 0) - (own(w, a) ?? 0));
}

/** Types whose elements hold a state: storage, and modules (whose inner states are theirs). */
const STATE_HOLDERS = new Set(["I", "C", "module", "RigidBody", "CompliantJoint"]);

/**
 * The element of the document a state belongs to: its own element when the document has it, else
 * the module it sits in (`link1.JA.p` -> `link1`); null when neither is a storage element or module.
 */
export function documentElement(state: string, doc: ModelDocument): string | null {
  const el = stateElement(state);
  if (el === null) return null;
  const holders = new Set(doc.elements.filter((e) => STATE_HOLDERS.has(e.type)).map((e) => e.id));
  if (holders.has(el)) return el;
  const outer = el.split(/[./]/)[0];
  return holders.has(outer) ? outer : null;
}

/** The storage elements (or modules) of the document that take part in a mode (see modeStates), largest first. */
export function modeElements(mode: FrequencyMode, doc: ModelDocument, threshold = 0.1): string[] {
  const out: string[] = [];
  for (const s of modeStates(mode, threshold)) {
    const el = documentElement(s, doc);
    if (el !== null && !out.includes(el)) out.push(el);
  }
  return out;
}

/** The modes worth a row: oscillating ones once (the one of a conjugate pair with im > 0), then real ones; by frequency. */
export function modeRows(modes: readonly FrequencyMode[]): FrequencyMode[] {
  return modes.filter((m) => m.eigenvalue[1] >= 0).sort((a, b) => a.frequency - b.frequency);
}

/** The Bode curves of a response: frequency (rad/s), magnitude (dB) and phase (degrees). */
export function bodeCurves(frequency: readonly number[], response: FrequencyResponse): [number[], (number | null)[], (number | null)[]] {
  const n = frequency.length;
  const mag = Array.from({ length: n }, (_, i) => decibels(response.magnitude[i]));
  const phase = Array.from({ length: n }, (_, i) => {
    const p = response.phase[i];
    return p === null || p === undefined || !Number.isFinite(p) ? null : p;
  });
  return [[...frequency], mag, phase];
}

/** The response of `output` to `input` in an answer, or null. */
export function responseOf(answer: Linearization | null, input: string | null, output: string | null): FrequencyResponse | null {
  return answer?.responses.find((r) => r.input === input && r.output === output) ?? answer?.responses[0] ?? null;
}

/** A number for a table or read-out: 4 significant digits, exponent form when very small or large. */
export function shortValue(v: number | null | undefined, digits = 4): string {
  if (v === null || v === undefined || !Number.isFinite(v)) return "–";
  if (v === 0) return "0";
  const a = Math.abs(v);
  return a >= 1e-3 && a < 1e6 ? String(Number(v.toPrecision(digits))) : v.toExponential(digits - 1);
}

/** A note of the answer as text: a string, or a diagnostic's message (and hint). */
export function noteText(note: unknown): string {
  if (typeof note === "string") return note;
  if (note && typeof note === "object") {
    const n = note as { message?: unknown; hint?: unknown };
    const msg = typeof n.message === "string" ? n.message : JSON.stringify(note);
    return typeof n.hint === "string" && n.hint ? `${msg} (${n.hint})` : msg;
  }
  return String(note);
}

/** The request body of `POST /api/linearize` (less the model). */
export interface LinearizeOptions {
  parameters?: Record<string, number>;
  inputs: string[];
  outputs: string[];
  at: OperatingPoint;
  frequencies?: { start: number; stop: number; count: number };
}

/** The operating point read from the tab's controls: equilibrium, or a time (a bad one reads as 0). */
export function operatingPoint(kind: "t" | "equilibrium", t: number): OperatingPoint {
  return kind === "equilibrium" ? "equilibrium" : { t: Number.isFinite(t) && t >= 0 ? t : 0 };
}

/** About `count` round ticks from `lo` to `hi` (1, 2 or 5 times a power of ten apart, the nearest to `count`). */
export function niceTicks(lo: number, hi: number, count = 5): number[] {
  if (!(hi > lo) || !Number.isFinite(lo) || !Number.isFinite(hi)) return [lo];
  const raw = (hi - lo) / Math.max(1, count);
  const p = 10 ** Math.floor(Math.log10(raw));
  const steps = [1, 2, 5, 10].map((m) => m * p);
  const step = steps.reduce((best, s) => (Math.abs(Math.log(s / raw)) < Math.abs(Math.log(best / raw)) ? s : best));
  const out: number[] = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : Number(v.toPrecision(12)));
  return out;
}

/** The box a pole-zero map shows: every point and the origin, with a margin; im symmetric. */
export function poleZeroBounds(points: readonly Complex[]): { re: [number, number]; im: [number, number] } {
  const re = [0, ...points.map((p) => p[0])].filter(Number.isFinite);
  const im = Math.max(0, ...points.map((p) => Math.abs(p[1])).filter(Number.isFinite));
  const lo = Math.min(...re);
  const hi = Math.max(...re);
  const span = Math.max(hi - lo, im * 2, 1e-9);
  const pad = 0.08 * span;
  const half = Math.max(im, 0.25 * span) + pad;
  return { re: [lo - pad, hi + pad], im: [-half, half] };
}

/** A natural frequency read as 0 when it is zero to rounding beside the fastest mode's (an integrator's 1e-13). */
export function zeroToRounding(frequency: number, fastest: number): number {
  return Math.abs(frequency) <= 1e-9 * Math.abs(fastest) ? 0 : frequency;
}
