/** Simulation results: CSV export, default plots, grouping of signal names for the picker. */

import type { ModelDocument, Plot } from "./document";

/** What a result depends on: the document without its layout, plots and name. */
export function resultKey(doc: ModelDocument): string {
  const { layout: _l, plots: _p, name: _n, description: _d, scene: _s, ...engine } = doc;
  return JSON.stringify(engine);
}
import type { SimulationResult } from "../api/wire";
import { own } from "./keys";

/** The values of one series, or undefined when the result has none of that name (`constructor` included). */
export function seriesOf(result: SimulationResult | null | undefined, name: string): (number | null)[] | undefined {
  const values = own(result?.series, name);
  return Array.isArray(values) ? values : undefined;
}

/** Longest export file name, before its extension. */
const MAX_FILE_NAME = 80;

/**
 * A model's name as a download's file name: letters, digits, `_`, `.` and `-` only (no path, no
 * markup, no leading dot), at most 80 characters, `model` when nothing is left.
 */
export function fileNameFor(name: string, extension: string): string {
  const base = name.replace(/[^\w.-]+/g, "_").replace(/^[._]+/, "").slice(0, MAX_FILE_NAME);
  return `${base || "model"}.${extension}`;
}

/** A header cell: quoted when a unit (the document's text) holds a comma, a quote or a line break. */
function headerCell(name: string, unit: string | null | undefined): string {
  const cell = unit ? `${name} [${unit}]` : name;
  return /[",\r\n]/.test(cell) ? `"${cell.replace(/"/g, '""')}"` : cell;
}

/**
 * The result as CSV: `t` then every series, one row per output time (as the CLI writes it);
 * with `units` (series -> unit, e.g. from describeSeries) each header carries its unit, `thetaA [rad]`.
 */
export function resultToCsv(result: SimulationResult, units?: (name: string) => string | null | undefined): string {
  const names = Object.keys(result.series);
  const lines = [[headerCell("t", units ? "s" : null), ...names.map((n) => headerCell(n, units?.(n)))].join(",")];
  for (let i = 0; i < result.t.length; i++) {
    lines.push([result.t[i], ...names.map((n) => seriesOf(result, n)?.[i])].map((v) => (v === undefined || v === null ? "" : String(v))).join(","));
  }
  return lines.join("\n") + "\n";
}

const GROUPS: [string, RegExp][] = [
  ["states", /\.(p|q)$/],
  ["efforts", /\.e$/],
  ["flows", /\.f$/],
  ["powers", /\.P$/],
  ["energies", /\.E$/],
];

/** Series names grouped for the picker: states, efforts, flows, powers, energies, named series. */
export function seriesGroups(names: string[]): [string, string[]][] {
  const out = new Map<string, string[]>();
  for (const n of names) {
    const g = GROUPS.find(([, re]) => re.test(n))?.[0] ?? "observers and outputs";
    if (!out.has(g)) out.set(g, []);
    out.get(g)!.push(n);
  }
  const order = ["observers and outputs", ...GROUPS.map(([g]) => g)];
  return order.filter((g) => out.has(g)).map((g) => [g, out.get(g)!]);
}

/** Plots for a model that names none: its named signals (observers and outputs), else its states. */
export function defaultPlots(result: SimulationResult): Plot[] {
  const groups = new Map(seriesGroups(Object.keys(result.series)));
  const named = groups.get("observers and outputs") ?? [];
  const states = groups.get("states") ?? [];
  const signals = (named.length ? named : states).slice(0, 6);
  return signals.length ? [{ title: named.length ? "Signals" : "States", signals }] : [];
}

/**
 * The series a slider pull needs: those of the document's plots that the last full result had.
 * Null means "everything" (no plots of its own, or nothing known yet).
 */
export function plottedSeries(plots: Plot[], known: string[]): string[] | null {
  if (plots.length === 0 || known.length === 0) return null;
  const have = new Set(known);
  const out = [...new Set(plots.flatMap((p) => p.signals))].filter((s) => have.has(s));
  return out.length ? out : null;
}

/** A CSV field: quoted (with its quotes doubled) when it holds a comma, quote or line break. */
function csvField(v: string): string {
  return /[",\r\n]/.test(v) ? `"${v.replace(/"/g, '""')}"` : v;
}

/**
 * A parameter study's result as CSV: one column per swept parameter, then the measure; one row per
 * grid point (the first parameter slowest, as the server orders the values); a failed run's value
 * is empty.
 */
export function studyToCsv(result: { axes: { parameter: string; values: number[] }[]; values: (number | null)[] }, measure: string): string {
  const lines = [[...result.axes.map((a) => a.parameter), measure].map(csvField).join(",")];
  const sizes = result.axes.map((a) => a.values.length);
  const total = sizes.reduce((p, n) => p * n, 1);
  for (let k = 0; k < total; k++) {
    let rest = k;
    const coords = new Array<number>(sizes.length);
    for (let d = sizes.length - 1; d >= 0; d--) {
      coords[d] = result.axes[d].values[rest % sizes[d]];
      rest = Math.floor(rest / sizes[d]);
    }
    const v = result.values[k];
    lines.push([...coords.map(String), v === null || v === undefined ? "" : String(v)].join(","));
  }
  return lines.join("\n") + "\n";
}
