/**
 * "Show the other valid assignments": pure helpers for stepping through the valid causal
 * assignments of a model (from `POST /api/classroom/assignments`), comparing each one's state
 * equations with the current ones line by line, and applying one (its overrides become strokes
 * fixed by hand on the document's bonds, so SCAP makes it from then on). The view is
 * ui/CausalChoices.tsx.
 */

import type { CausalAssignment } from "../api/wire";
import type { ModelDocument } from "./document";
import type { CanvasOverlay, End } from "./overlay";

/** One line of an equation list, marked when the other list does not have it. */
export interface EquationLine {
  key: string;
  latex: string;
  differs: boolean;
}

function lines(a: Pick<CausalAssignment, "equations" | "definitions">): { key: string; latex: string }[] {
  return [
    ...a.equations.map((e) => ({ key: `eq:${e.state}`, latex: e.latex })),
    ...a.definitions.map((d) => ({ key: `def:${d.name}`, latex: d.latex })),
  ];
}

/**
 * The current assignment's equations and another's, each line marked `differs` when the other
 * side has no identical line (the same LaTeX): what changes when the other choice is taken.
 */
export function compareEquations(
  current: Pick<CausalAssignment, "equations" | "definitions">,
  other: Pick<CausalAssignment, "equations" | "definitions">,
): { current: EquationLine[]; other: EquationLine[] } {
  const a = lines(current);
  const b = lines(other);
  const inA = new Set(a.map((l) => l.latex));
  const inB = new Set(b.map((l) => l.latex));
  return {
    current: a.map((l) => ({ ...l, differs: !inB.has(l.latex) })),
    other: b.map((l) => ({ ...l, differs: !inA.has(l.latex) })),
  };
}

/** The document with these strokes fixed by hand (each bond's `causality`); other bonds unchanged. */
export function applyOverrides(doc: ModelDocument, overrides: Record<string, End>): ModelDocument {
  if (Object.keys(overrides).length === 0) return doc;
  return {
    ...doc,
    bonds: doc.bonds.map((b) =>
      Object.prototype.hasOwnProperty.call(overrides, b.id) ? { ...b, causality: { stroke: overrides[b.id], strength: "fixed" } } : b,
    ),
  };
}

/** What the canvas shows for an assignment: its strokes, the bonds where it differs lit. */
export function choiceOverlay(a: CausalAssignment): CanvasOverlay {
  return { mode: "choices", strokes: { ...a.strokes }, bonds: [...a.differs] };
}

/** "2 of 3" with what the assignment is: SCAP's own, or which storage elements are in derivative causality. */
export function describeAssignment(a: CausalAssignment, index: number, count: number): string {
  const derivative = Object.entries(a.storage)
    .filter(([, k]) => k === "derivative")
    .map(([id]) => id);
  const what = a.scap ? "the current one (SCAP's)" : `differs on ${a.differs.join(", ")}`;
  const storage = derivative.length ? `; derivative causality: ${derivative.join(", ")}` : "";
  return `Assignment ${index + 1} of ${count}: ${what}${storage}`;
}
