/**
 * The read-only rule of a shared model (opened from a share link): a student may *tune* it, and
 * nothing else.
 *
 * Tuning is changing the value of one of the model's parameters (`doc.parameters`) from a number
 * to another number: what a parameter's slider or its value field does. Not tuning, so refused:
 * - structure: elements, bonds, their ports and dimensions, modules;
 * - names: element ids and labels, parameter names (adding or removing a parameter), the model's
 *   name and description;
 * - laws: element parameters, initial values, observers, outputs, and a parameter whose value is
 *   or would become an expression;
 * - settings: the simulation, the plots, the 3D scene, a parameter's unit, range and description,
 *   and the layout on the canvas.
 */

import type { ModelDocument, Parameter } from "./document";
import { deepEqual } from "./history";
import { own } from "./keys";

const isNumber = (v: unknown): v is number => typeof v === "number" && Number.isFinite(v);

function sameExceptValue(a: Parameter, b: Parameter): boolean {
  const { value: _a, ...restA } = a;
  const { value: _b, ...restB } = b;
  return deepEqual(restA, restB);
}

/** Whether going from `before` to `after` is only tuning (see above). Equal documents are. */
export function isTuning(before: ModelDocument, after: ModelDocument): boolean {
  const { parameters: pa, ...restA } = before;
  const { parameters: pb, ...restB } = after;
  if (!deepEqual(restA, restB)) return false;
  const names = Object.keys(pa);
  if (names.length !== Object.keys(pb).length) return false;
  return names.every((name) => {
    const a = pa[name];
    const b = own(pb, name);
    if (!b || !sameExceptValue(a, b)) return false;
    return a.value === b.value || (isNumber(a.value) && isNumber(b.value));
  });
}

/** Names of the parameters whose value differs from the shared document's, in the model's order. */
export function tunedParameters(doc: ModelDocument, shared: ModelDocument): string[] {
  return Object.keys(doc.parameters).filter((name) => {
    const was = own(shared.parameters, name);
    return was !== undefined && doc.parameters[name].value !== was.value;
  });
}

/** The document with every parameter value back to the shared document's (itself a tuning). */
export function resetTuning(doc: ModelDocument, shared: ModelDocument): ModelDocument {
  const tuned = tunedParameters(doc, shared);
  if (tuned.length === 0) return doc;
  const parameters = { ...doc.parameters };
  for (const name of tuned) parameters[name] = { ...parameters[name], value: own(shared.parameters, name)!.value };
  return { ...doc, parameters };
}

/** Positions of a parameter's slider: the range input runs over 0..SLIDER_STEPS. */
export const SLIDER_STEPS = 1000;

/**
 * Above this ratio of max to min (both positive) a slider is logarithmic: over three decades
 * (Ks1 1e3..1e6) a linear one leaves the first decade a tenth of a millimetre per step.
 */
export const LOG_SLIDER_RATIO = 100;

/** Whether the slider over [min, max] runs on a log scale (see LOG_SLIDER_RATIO). */
export function isLogSlider(min: number, max: number): boolean {
  return min > 0 && max / min > LOG_SLIDER_RATIO;
}

/**
 * Where a value sits on its slider, 0..SLIDER_STEPS (clamped; fractional: showing the thumb
 * there never changes the value, only the user's pull does).
 */
export function sliderPosition(value: number, min: number, max: number): number {
  const v = Math.min(max, Math.max(min, value));
  const f = isLogSlider(min, max) ? Math.log(v / min) / Math.log(max / min) : (v - min) / (max - min);
  return Number.isFinite(f) ? f * SLIDER_STEPS : 0;
}

/**
 * The value at a slider position the user pulled to, rounded to 4 significant digits (a pull
 * to the middle of 1e3..1e6 gives 31620, not 31622.776...); the ends give min and max exactly.
 */
export function sliderValue(position: number, min: number, max: number): number {
  if (position <= 0) return min;
  if (position >= SLIDER_STEPS) return max;
  const f = position / SLIDER_STEPS;
  const v = isLogSlider(min, max) ? min * Math.pow(max / min, f) : min + f * (max - min);
  return Math.min(max, Math.max(min, Number(v.toPrecision(4))));
}
