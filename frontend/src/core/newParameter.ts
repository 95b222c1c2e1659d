/**
 * "Create parameter F0": a name typed in an element's field before any parameter has it. The
 * analysis reports it (code `unknown-name`, naming the element and the field; the strokes stay
 * assigned, causality does not depend on values); the inspector offers to create it, with the
 * field's unit in the document's domain and a slider range around its value. Pure.
 */

import type { Diagnostic } from "../api/wire";
import { domainUnit, type Domain } from "./domains";
import type { Parameter, ParameterValue } from "./document";
import { hasOwn } from "./keys";

const UNKNOWN = /unknown name '([A-Za-z_][A-Za-z0-9_]*)'/;

/** The names a field's diagnostics call unknown, each once, in the order they are reported. */
export function unknownNames(problems: Diagnostic[], known: Record<string, unknown> = {}): string[] {
  const out: string[] = [];
  for (const d of problems) {
    if (d.code !== "unknown-name") continue;
    const m = UNKNOWN.exec(d.message);
    if (m && !out.includes(m[1]) && !hasOwn(known, m[1])) out.push(m[1]);
  }
  return out;
}

/** A slider's range around a value: 0 .. 2v for a positive one, 2v .. 0 for a negative one, -1 .. 1 for 0. */
export function sliderRange(value: number): { min: number; max: number } {
  if (value > 0) return { min: 0, max: 2 * value };
  if (value < 0) return { min: 2 * value, max: 0 };
  return { min: -1, max: 1 };
}

/** What the new parameter is made from: the field's text, its library unit, what it replaces. */
export interface Offer {
  name: string;
  /** The field's text, as committed (`F0`, or `2*F0`). */
  text: string;
  /** The field's unit in the element library (`effort`, `effort*time/flow`), if it has one. */
  unit?: string;
  domain: Domain;
  /** The field's value before the name was typed, or the field's default. */
  replaced?: ParameterValue | null;
  /** Where it is used, for its description: `Se1 effort`. */
  usedBy: string;
}

/**
 * The parameter to create: its value the number it replaces (1 when that was 0 or not a
 * number), a slider from `sliderRange`, and the field's unit in the domain when the field is
 * the name alone (in `2*F0` the unit of F0 is not the field's).
 */
export function offeredParameter(offer: Offer): Parameter {
  const old = offer.replaced;
  const value = typeof old === "number" && Number.isFinite(old) && old !== 0 ? old : 1;
  const alone = offer.text.trim() === offer.name;
  const unit = alone ? domainUnit(offer.unit, offer.domain) : undefined;
  const p: Parameter = { value, ...sliderRange(value), description: `created for ${offer.usedBy}` };
  if (unit && unit !== "-") p.unit = unit;
  return p;
}
