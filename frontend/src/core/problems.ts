/** Which diagnostics belong next to which field of the side panel. */

import type { Diagnostic } from "../api/wire";

/**
 * Diagnostics about one field of an element (`elements[3].parameters.effort`, `...initial`): the
 * diagnostic names the element and its `field` path ends with the field's name.
 */
export function fieldProblems(diagnostics: Diagnostic[] | undefined, elementId: string, name: string): Diagnostic[] {
  return (diagnostics ?? []).filter((d) => {
    if (!d.field) return false;
    const f = d.field;
    const namesField = f === name || f.endsWith(`.${name}`) || f.endsWith(`[${JSON.stringify(name)}]`);
    return namesField && ((d.elements ?? []).includes(elementId) || f.includes(`${elementId}.`));
  });
}

/** Diagnostics about a model parameter (`model.parameters.K.value`, `parameters.K`). */
export function parameterProblems(diagnostics: Diagnostic[] | undefined, name: string): Diagnostic[] {
  const re = new RegExp(`(^|\\.)parameters\\.${name.replace(/[^A-Za-z0-9_]/g, "")}(\\.|$)`);
  return (diagnostics ?? []).filter((d) => !!d.field && re.test(d.field) && !/elements\[/.test(d.field));
}
