/**
 * Series of a result named for people: `A_b2.f` is "JA flow (omegaA)", the flow of the bond into
 * the inertia JA, which the output `omegaA = wA.f` also reads (a 1-junction's bonds share its
 * flow, a 0-junction's its effort). Each series gets a quantity (momentum, flow, power, or for an
 * observer or output the one its unit names: rad/s is an angular velocity) and a unit: the
 * observer's or output's own, or that of the output which reads the same signal. The plots label
 * their legends and Y axes with these; the pickers list them.
 */

import { elementLabel, type Element, type ModelDocument } from "./document";
import { domainOf, signalUnit } from "./domains";
import { dict, own } from "./keys";

export interface SeriesInfo {
  /** The series' name in the result (`A_b2.f`, `JA.p`, `omegaA`). */
  name: string;
  /** For people: "JA flow (omegaA)", "JA momentum", "omegaA". */
  label: string;
  /** What it measures: "flow", "angular velocity", "power". */
  quantity: string;
  /** Its unit when the document says it ("rad/s"), else null. */
  unit: string | null;
}

/** Quantities of the units models use (SI, as the library's models write them). */
const QUANTITY_OF_UNIT: Record<string, string> = {
  rad: "angle",
  "rad/s": "angular velocity",
  "rad/s^2": "angular acceleration",
  "N m": "torque",
  "N·m": "torque",
  Nm: "torque",
  N: "force",
  m: "position",
  "m/s": "velocity",
  "m/s^2": "acceleration",
  W: "power",
  J: "energy",
  V: "voltage",
  A: "current",
  Pa: "pressure",
  "m^3/s": "volume flow",
  "m³/s": "volume flow",
  "kg m/s": "momentum",
  "N m s": "angular momentum",
  s: "time",
  "-": "ratio",
};

const KINDS: Record<string, string> = { e: "effort", f: "flow", P: "power", p: "momentum", q: "displacement", E: "energy", W: "work" };

const nameOf = (e: Element) => (e.type === "0" || e.type === "1" ? (e.label && e.label.trim() !== "" ? e.label : e.id) : elementLabel(e).replace(/^[^:]+:\s*/, ""));

/** A series' label with its unit, as a legend shows it: "JA flow (omegaA) [rad/s]". */
export function seriesTitle(info: SeriesInfo): string {
  return info.unit ? `${info.label} [${info.unit}]` : info.label;
}

/**
 * A Y axis' label for the series on it: "angular velocity (rad/s)" when they share quantity and
 * unit; the shared unit alone when only that is shared ("rad"); else the quantities, in order.
 */
export function axisLabel(infos: SeriesInfo[]): string {
  if (infos.length === 0) return "";
  const units = new Set(infos.map((i) => i.unit ?? ""));
  const quantities = [...new Set(infos.map((i) => i.quantity))];
  const unit = units.size === 1 ? [...units][0] : "";
  const q = quantities.length <= 2 ? quantities.join(", ") : "values";
  return unit ? `${q} (${unit})` : q;
}

/** Every series of `names` described for people, from the document that produced them. */
export function describeSeries(doc: ModelDocument, names: string[]): Record<string, SeriesInfo> {
  const elements = dict(doc.elements.map((e) => [e.id, e] as [string, Element]));
  const bonds = dict(doc.bonds.map((b) => [b.id, b] as [string, (typeof doc.bonds)[number]]));
  // Named signals: observers and outputs, with the plain signal each output reads.
  const named = dict<{ unit: string | null; reads: string | null }>();
  for (const o of doc.observers) named[o.name] = { unit: o.unit?.trim() || null, reads: null };
  for (const [n, o] of Object.entries(doc.outputs)) named[n] = { unit: o.unit?.trim() || null, reads: /^[A-Za-z_][\w]*\.[efpq]$/.test(o.expression.trim()) ? o.expression.trim() : null };
  /** Signals a bond's effort or flow equals: itself, and the junction's at an end whose common variable it is. */
  const sameAs = (bondId: string, kind: string): string[] => {
    const b = own(bonds, bondId);
    const out = [`${bondId}.${kind}`];
    if (!b) return out;
    for (const end of [b.from, b.to]) {
      const t = own(elements, end)?.type;
      if ((t === "1" && kind === "f") || (t === "0" && kind === "e")) out.push(`${end}.${kind}`);
    }
    return out;
  };
  const readers = (signals: string[]) => Object.entries(named).filter(([, v]) => v.reads !== null && signals.includes(v.reads));
  const out = dict<SeriesInfo>();
  for (const name of names) {
    const mine = own(named, name);
    if (mine) {
      out[name] = { name, label: name, quantity: (mine.unit && own(QUANTITY_OF_UNIT, mine.unit)) || "value", unit: mine.unit };
      continue;
    }
    const m = /^(.+)\.([efPpqEW])$/.exec(name);
    const kind = m ? own(KINDS, m[2]) : undefined;
    if (!m || !kind) {
      out[name] = { name, label: name, quantity: "value", unit: null };
      continue;
    }
    const [, owner, k] = m;
    const bond = own(bonds, owner);
    let who: string;
    let same: string[];
    if (bond) {
      const ends = [own(elements, bond.from), own(elements, bond.to)];
      const element = ends.find((e) => e && e.type !== "0" && e.type !== "1") ?? null;
      who = element ? nameOf(element) : `bond ${owner}`;
      same = k === "e" || k === "f" ? sameAs(owner, k) : [name];
    } else {
      const element = own(elements, owner);
      who = element ? nameOf(element) : owner;
      same = [name];
    }
    const alias = readers(same);
    const unit = alias.find(([, v]) => v.unit)?.[1].unit ?? signalUnit(k, domainOf(doc));
    const quantity = (unit && own(QUANTITY_OF_UNIT, unit)) || kind;
    const label = `${who} ${kind}${alias.length ? ` (${alias.map(([n]) => n).join(", ")})` : ""}`;
    out[name] = { name, label, quantity, unit };
  }
  return out;
}

/** A value in a legend: four significant digits, never "-0", "—" where there is none. */
export function legendValue(v: number | null | undefined): string {
  if (v === null || v === undefined || !Number.isFinite(v)) return "—";
  if (v === 0) return "0"; // and -0
  const a = Math.abs(v);
  const s = a >= 1e-3 && a < 1e6 ? String(Number(v.toPrecision(4))) : v.toExponential(3);
  return s === "-0" ? "0" : s;
}
