/**
 * What the canvas draws over the document while a classroom view is active (the step player,
 * a traced equation, an exercise): its own module, so that the store, the classroom helpers and
 * the exercises can all name it without importing one another. Types only.
 */

/** A bond's end: where a causal stroke sits (`from` or `to`). */
export type End = "from" | "to";

/**
 * What the canvas draws over the document while a classroom view is active (or a mode of the
 * Frequency tab is chosen: `mode: "modes"` lights its storage elements; another valid causal
 * assignment is shown: `mode: "choices"`): strokes instead of
 * the analysis's (a bond not named has none), elements and bonds to highlight (in order: the
 * canvas draws their strokes one after the other), per-bond marks, and whether bond ends take
 * clicks (an exercise).
 */
export interface CanvasOverlay {
  mode: "steps" | "trace" | "exercise" | "modes" | "choices";
  /** When given, the strokes drawn instead of the analysis's. */
  strokes?: Record<string, End | null>;
  elements?: string[];
  bonds?: string[];
  /** Wrong (false) or right (true) strokes, with the reason. */
  marks?: Record<string, { correct: boolean; reason: string }>;
  /** Bond ends take clicks (`[data-bond-end]`). */
  editable?: boolean;
}
