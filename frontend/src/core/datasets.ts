/**
 * Measured data sets of a model (issue #16), the pure part: what the parse endpoint is asked
 * (`POST /api/datasets/parse`: which column is time, units), the header a pasted file shows
 * before it is read, the edits that add and remove `datasets[NAME]`, the measured columns a plot
 * can show (`NAME.COLUMN`, as laws read them), how they are laid over a result on one time axis,
 * and the residual of a simulated series at the measured times. No React here.
 *
 * Names, headers and units are user text: they are kept in Maps and prototype-free records
 * (core/keys.ts), never used as plain object keys, and shown by the panels as text only.
 */

import { CommandError } from "./errors";
import { isIdentifier, type Dataset, type ModelDocument } from "./document";

export type { DataColumn, Dataset } from "./document";
import { dict, hasOwn, own } from "./keys";

// -- reading a file ------------------------------------------------------------------------------

/** A column of a file's header: its name and the unit written beside it (`angle [rad]`). */
export interface HeaderColumn {
  name: string;
  unit: string;
}

/** The separator a CSV's header uses, as the server reads it: tab, then semicolon, else comma. */
export function separatorOf(line: string): "," | ";" | "\t" {
  if (line.includes("\t")) return "\t";
  if (line.includes(";")) return ";";
  return ",";
}

/**
 * The columns of a file's header line (its first non-empty line), with their units, so the panel
 * can offer the time column and the units before the file is sent. The server is the judge of
 * the file; this only reads names (`tau [N m]`, `angle (rad)`, `"x"`).
 */
export function headerColumns(text: string): HeaderColumn[] {
  const line = text.split(/\r?\n/).find((l) => l.trim() !== "" && !l.trim().startsWith("#"));
  if (!line) return [];
  return line.split(separatorOf(line)).map((cell) => {
    const c = cell.trim().replace(/^"(.*)"$/, "$1").trim();
    const m = /^(.*?)\s*[[(]([^\])]*)[\])]\s*$/.exec(c);
    return m ? { name: m[1].trim(), unit: m[2].trim() } : { name: c, unit: "" };
  });
}

/** The column the server takes as time when none is chosen: `time` or `t`, else the first. */
export function defaultTimeColumn(columns: HeaderColumn[]): string {
  return (columns.find((c) => /^(time|t)$/i.test(c.name)) ?? columns[0])?.name ?? "";
}

/** What the Data tab's form holds before "Add to model". */
export interface DatasetForm {
  csv: string;
  name: string;
  /** The time column by its header ("" lets the server choose). */
  time: string;
  /** Units typed by column name, replacing the header's ("" keeps the header's). */
  units: Map<string, string>;
  source: string;
  interpolation: "linear" | "hold";
  outside: "hold" | "zero" | "refuse";
}

/** The body of `POST /api/datasets/parse` for the form (units only where one was typed). */
export function parseRequest(form: DatasetForm): {
  csv: string;
  name: string;
  time?: string;
  units?: Record<string, string>;
  source: string;
  interpolation: "linear" | "hold";
  outside: "hold" | "zero" | "refuse";
} {
  const units = dict<string>([...form.units].map(([k, v]) => [k, v.trim()] as const).filter(([, v]) => v !== ""));
  return {
    csv: form.csv,
    name: form.name.trim(),
    ...(form.time ? { time: form.time } : {}),
    ...(Object.keys(units).length ? { units } : {}),
    source: form.source.slice(0, 2000),
    interpolation: form.interpolation,
    outside: form.outside,
  };
}

/** A data set's name from a file's: its stem made an identifier (`run 2.csv` is `run_2`). */
export function nameFromFile(file: string): string {
  const stem = file.replace(/\.[^.]*$/, "").replace(/[^A-Za-z0-9_]/g, "_").replace(/^[^A-Za-z]+/, "");
  return (stem || "data").slice(0, 64);
}

/** What is wrong with the form before it is sent, or null. */
export function formProblem(form: Pick<DatasetForm, "csv" | "name">): string | null {
  if (form.csv.trim() === "") return "choose a CSV file or paste its text";
  if (!isIdentifier(form.name.trim())) return "name: a letter or _, then letters, digits or _ (as expressions read NAME.COLUMN)";
  return null;
}

// -- the document's data sets --------------------------------------------------------------------

/** The model's data sets, by name (a Map: any name is an ordinary key). */
export function datasetsOf(doc: Pick<ModelDocument, "datasets">): Map<string, Dataset> {
  return new Map(Object.entries(doc.datasets ?? {}));
}

/** Names a data set may not take: elements, bonds, parameters, observers and outputs of the model. */
function takenNames(doc: ModelDocument): Set<string> {
  return new Set([...doc.elements.map((e) => e.id), ...doc.bonds.map((b) => b.id), ...Object.keys(doc.parameters), ...doc.observers.map((o) => o.name), ...Object.keys(doc.outputs)]);
}

/** Add the data set, or replace the one of that name. Refused (CommandError) for a name in use. */
export function setDataset(doc: ModelDocument, name: string, dataset: Dataset): ModelDocument {
  if (!isIdentifier(name)) throw new CommandError(`${JSON.stringify(name)} is not a usable data set name`);
  if (takenNames(doc).has(name)) throw new CommandError(`${JSON.stringify(name)} is already the name of something in the model: choose another for the data set`);
  return { ...doc, datasets: dict([...datasetsOf(doc).entries(), [name, dataset] as const]) };
}

/** Remove a data set (plots showing its columns keep their names: they are listed as not in the result). */
export function deleteDataset(doc: ModelDocument, name: string): ModelDocument {
  if (!hasOwn(doc.datasets, name)) return doc;
  const rest = datasetsOf(doc);
  rest.delete(name);
  return { ...doc, datasets: dict(rest) };
}

/** A line of the data sets' list: "41 rows · tau [N m], x [m]". */
export function datasetSummary(d: Dataset): string {
  const cols = Object.entries(d.columns).map(([c, col]) => (col.unit ? `${c} [${col.unit}]` : c));
  const span = d.time.length ? ` · t = ${d.time[0]}…${d.time[d.time.length - 1]} s` : "";
  return `${d.time.length} rows${span} · ${cols.join(", ")}`;
}

// -- measured columns as signals -----------------------------------------------------------------

/** A measured column: its signal name, times and values, and unit. */
export interface MeasuredSeries {
  signal: string;
  dataset: string;
  column: string;
  t: number[];
  values: number[];
  unit: string;
}

/** Every measured column of the model as a signal name, `NAME.COLUMN`. */
export function measuredSignals(doc: Pick<ModelDocument, "datasets">): string[] {
  return [...datasetsOf(doc)].flatMap(([n, d]) => Object.keys(d.columns).map((c) => `${n}.${c}`));
}

/** The measured column a signal names (`NAME.COLUMN`), or undefined when it is not one. */
export function measuredSeries(datasets: Map<string, Dataset>, signal: string): MeasuredSeries | undefined {
  const dot = signal.indexOf(".");
  if (dot <= 0) return undefined;
  const [dataset, column] = [signal.slice(0, dot), signal.slice(dot + 1)];
  const d = datasets.get(dataset);
  const col = d ? own(d.columns, column) : undefined;
  if (!d || !col) return undefined;
  return { signal, dataset, column, t: d.time, values: col.values, unit: col.unit ?? "" };
}

/**
 * Simulated series and measured columns on one x array, as uPlot draws them with one shared
 * cursor: the union of the result's times and every column's times, sorted, equal times merged;
 * each series has its own values at its own times and null elsewhere (the simulated lines span
 * the gaps; the measured points are drawn where they are).
 */
export function alignOverlay(t: readonly number[], simulated: readonly (readonly (number | null)[])[], measured: readonly { t: readonly number[]; values: readonly number[] }[]): (number | null)[][] {
  const all = [t, ...measured.map((m) => m.t)];
  const xs = [...new Set(all.flat())].sort((a, b) => a - b);
  const at = new Map(xs.map((x, i) => [x, i]));
  const place = (times: readonly number[], values: readonly (number | null)[]) => {
    const out: (number | null)[] = new Array<number | null>(xs.length).fill(null);
    times.forEach((x, i) => (out[at.get(x)!] = values[i] ?? null));
    return out;
  };
  return [xs, ...simulated.map((s) => place(t, s)), ...measured.map((m) => place(m.t, m.values))];
}

/**
 * A series read at time `x` by straight lines between its samples (times increasing), or null
 * outside its span or where a neighbour is missing.
 */
export function interpolateAt(t: readonly number[], y: readonly (number | null)[], x: number): number | null {
  const n = t.length;
  if (n === 0 || !(x >= t[0] && x <= t[n - 1])) return null;
  let lo = 0;
  let hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (t[mid] <= x) lo = mid;
    else hi = mid;
  }
  const [a, b] = [y[lo], y[hi]];
  if (a === null || a === undefined || b === null || b === undefined) return null;
  if (t[hi] === t[lo] || x === t[lo]) return a;
  return a + ((b - a) * (x - t[lo])) / (t[hi] - t[lo]);
}

/** The residual at each measured time: the simulated series interpolated there minus the measurement. */
export function residual(t: readonly number[], simulated: readonly (number | null)[], measured: { t: readonly number[]; values: readonly number[] }): (number | null)[] {
  return measured.t.map((x, i) => {
    const s = interpolateAt(t, simulated, x);
    return s === null ? null : s - measured.values[i];
  });
}

/** The root mean square of the residuals there are (null when there are none). */
export function rms(values: readonly (number | null)[]): number | null {
  const v = values.filter((x): x is number => x !== null && Number.isFinite(x));
  return v.length ? Math.sqrt(v.reduce((s, x) => s + x * x, 0) / v.length) : null;
}
