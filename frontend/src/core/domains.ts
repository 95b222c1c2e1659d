/**
 * Physical domains: a document's `domain`, chosen once, names the units its efforts, flows and
 * element parameters are shown in (rotation: N·m and rad/s, an I's inertance in kg·m²). The
 * element library states each parameter's unit as a quantity of effort, flow and time
 * (`effort*time/flow`); `domainUnit` reads that quantity in the domain's units. The "generic"
 * domain shows the quantity as it is. A view only: the engine never reads the domain.
 */

import { own } from "./keys";

/** The domains a document can be in (backend/bondstudio/model/document.py `Domain`). */
export type Domain = "generic" | "rotation" | "translation" | "electrical" | "hydraulic";

/** The quantities the element library states units in, and the two states. */
export type Quantity = "effort" | "flow" | "momentum" | "displacement" | "inertance" | "compliance" | "stiffness" | "resistance";

/** Each library unit expression (as GET /api/elements gives it) and the quantity it is. */
const QUANTITY_OF: Record<string, Quantity> = {
  effort: "effort",
  flow: "flow",
  "effort*time": "momentum",
  "flow*time": "displacement",
  "effort*time/flow": "inertance",
  "flow*time/effort": "compliance",
  "effort/(flow*time)": "stiffness",
  "effort/flow": "resistance",
};

const UNITS: Record<Exclude<Domain, "generic">, Record<Quantity, string>> = {
  rotation: {
    effort: "N·m", flow: "rad/s", momentum: "N·m·s", displacement: "rad",
    inertance: "kg·m²", compliance: "rad/(N·m)", stiffness: "N·m/rad", resistance: "N·m·s/rad",
  },
  translation: {
    effort: "N", flow: "m/s", momentum: "N·s", displacement: "m",
    inertance: "kg", compliance: "m/N", stiffness: "N/m", resistance: "N·s/m",
  },
  electrical: {
    effort: "V", flow: "A", momentum: "Wb", displacement: "C",
    inertance: "H", compliance: "F", stiffness: "1/F", resistance: "Ω",
  },
  hydraulic: {
    effort: "Pa", flow: "m³/s", momentum: "Pa·s", displacement: "m³",
    inertance: "Pa·s²/m³", compliance: "m³/Pa", stiffness: "Pa/m³", resistance: "Pa·s/m³",
  },
};

/** The domains in the order the selector lists them, each with its name for people. */
export const DOMAINS: { domain: Domain; label: string }[] = [
  { domain: "generic", label: "generic (effort, flow)" },
  { domain: "rotation", label: "rotation (N·m, rad/s)" },
  { domain: "translation", label: "translation (N, m/s)" },
  { domain: "electrical", label: "electrical (V, A)" },
  { domain: "hydraulic", label: "hydraulic (Pa, m³/s)" },
];

/** Whether a value is one of the domains (a document's field read from anywhere). */
export function isDomain(value: unknown): value is Domain {
  return DOMAINS.some((d) => d.domain === value);
}

/** A document's domain: its own when it names one, else "generic" (older documents). */
export function domainOf(doc: { domain?: unknown }): Domain {
  return isDomain(doc.domain) ? doc.domain : "generic";
}

/**
 * A library unit (`effort*time/flow`) in the domain's units (`kg·m²` in rotation). A unit that
 * is no quantity of effort and flow (`-`, `s`, a model's own `rad`) and every unit in the
 * generic domain are shown as they are.
 */
export function domainUnit(unit: string | undefined, domain: Domain): string | undefined {
  if (unit === undefined || domain === "generic") return unit;
  const quantity = own(QUANTITY_OF, unit.replace(/\s+/g, ""));
  return quantity ? UNITS[domain][quantity] : unit;
}

/** The library quantity of each variable a result names (`b2.e`, `JA.p`, `b2.P`). */
const SIGNAL_QUANTITY: Record<string, string> = { e: "effort", f: "flow", p: "effort*time", q: "flow*time" };

/**
 * The unit of a result's variable in the domain: a bond's effort `e` and flow `f`, a storage
 * element's state `p` or `q`, power `P` in W, energy `E` and work `W` in J; null in the generic
 * domain (and for anything else), where the document alone names units.
 */
export function signalUnit(variable: string, domain: Domain): string | null {
  if (domain === "generic") return null;
  if (variable === "P") return "W";
  if (variable === "E" || variable === "W") return "J";
  const quantity = own(SIGNAL_QUANTITY, variable);
  return quantity ? (domainUnit(quantity, domain) ?? null) : null;
}

/** The unit of a storage element's state (`p`: momentum, `q`: displacement) in the domain. */
export function stateUnit(state: string, domain: Domain): string {
  return domainUnit(state === "p" ? "effort*time" : "flow*time", domain) ?? "";
}
