/**
 * State equations grouped by the module instance they come from. A module's inner names are
 * prefixed with its instance id (`link1__M_x.p`, see backend/bondstudio/pipeline/flatten.py), so a
 * model with modules has many equations; grouped, each instance is one line that opens.
 */

import type { ModelDocument } from "./document";

export interface EquationGroup<E> {
  /** The module instance (element id), or null for the model's own equations. */
  module: string | null;
  /** What the group is called: `link1 (RigidBody)`. */
  title: string;
  equations: E[];
}

/** The module instance an equation's state belongs to (the outermost one), or null. */
export function moduleOf(state: string | null | undefined): string | null {
  if (!state) return null;
  const i = state.indexOf("__");
  return i > 0 ? state.slice(0, i) : null;
}

/** The model's own equations first, then one group per module instance, in order of appearance. */
export function groupEquations<E extends { state?: string | null }>(equations: E[], doc: Pick<ModelDocument, "elements">): EquationGroup<E>[] {
  const own: E[] = [];
  const groups = new Map<string, E[]>();
  for (const e of equations) {
    const m = moduleOf(e.state);
    if (m === null) own.push(e);
    else groups.set(m, [...(groups.get(m) ?? []), e]);
  }
  const out: EquationGroup<E>[] = own.length ? [{ module: null, title: "", equations: own }] : [];
  for (const [m, eqs] of groups) {
    const el = doc.elements.find((x) => x.id === m);
    const type = el ? (el.type === "module" ? el.module ?? "module" : el.type) : null;
    out.push({ module: m, title: type ? `${m} (${type})` : m, equations: eqs });
  }
  return out;
}

/** Groups start open when the whole list is short enough to read at once. */
export const OPEN_GROUPS_UP_TO = 12;
