/**
 * Exercises: a teacher marks a model as one (`layout.exercise = true`, editor-only data the engine
 * never reads); a student sees the graph without strokes, places them by clicking bond ends and
 * has them checked against SCAP by the server. Pure helpers; the view is ui/Exercise.tsx.
 */

import type { StrokeCheck } from "../api/wire";
import type { ModelDocument } from "./document";
import type { CanvasOverlay, End } from "./overlay";

export type Strokes = Record<string, End | null>;

/**
 * A student's work on an exercise, kept in the editor's store (not in the panel), so that it
 * survives the panel being shown elsewhere (presenter mode) and back. `key` names the document
 * it is for; work for another document is not used.
 */
export interface ExerciseWork {
  key: string;
  solving: boolean;
  strokes: Strokes;
  checks: StrokeCheck[] | null;
}

export function isExercise(doc: ModelDocument): boolean {
  return doc.layout.exercise === true;
}

/** Mark the document as an exercise, or not. */
export function setExercise(doc: ModelDocument, on: boolean): ModelDocument {
  if (isExercise(doc) === on) return doc;
  const layout = { ...doc.layout };
  if (on) layout.exercise = true;
  else delete layout.exercise;
  return { ...doc, layout };
}

/** A click on a bond end: the stroke goes there, or, when it is there already, it goes away. */
export function toggleStroke(strokes: Strokes, bond: string, end: End): Strokes {
  const next = { ...strokes };
  if (next[bond] === end) delete next[bond];
  else next[bond] = end;
  return next;
}

/** The strokes as the server takes them: every bond of the document, null where none is placed. */
export function strokesToCheck(doc: ModelDocument, strokes: Strokes): Record<string, End | null> {
  return Object.fromEntries(doc.bonds.map((b) => [b.id, strokes[b.id] ?? null]));
}

/** Checks that still hold: a bond whose stroke changed since the check has no verdict any more. */
export function currentChecks(checks: StrokeCheck[] | null, strokes: Strokes): StrokeCheck[] | null {
  if (!checks) return null;
  return checks.filter((c) => (strokes[c.bond] ?? null) === c.given);
}

/** What the canvas shows while a student works: their strokes, ends to click, the verdicts. */
export function exerciseOverlay(strokes: Strokes, checks: StrokeCheck[] | null): CanvasOverlay {
  const marks: CanvasOverlay["marks"] = {};
  for (const c of currentChecks(checks, strokes) ?? []) {
    if (c.status === "open") continue; // no stroke there to mark
    marks[c.bond] = { correct: c.correct, reason: c.reason };
  }
  return { mode: "exercise", strokes: { ...strokes }, editable: true, marks };
}
