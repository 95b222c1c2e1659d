/**
 * The editor store: the one source of truth for the document, the selection and the derived
 * state (library, analysis, simulation results). Framework-free: React reads it through
 * `useSyncExternalStore` (see hooks/useEditor.ts); the canvas sends its gestures back as commands.
 *
 * Only the document is in the undo history. A gesture (a drag, a slider pull) is opened with
 * `beginGesture` and every `apply` until `endGesture` folds into one undo step.
 */

import type { Analysis, SimulationResult } from "../api/wire";
import { emptyDocument, type ModelDocument } from "./document";
import { diffDocuments, History } from "./history";
import type { Library } from "./library";
import { CommandError } from "./commands";
import { serializeDocument } from "./convert";
import type { CanvasOverlay } from "./overlay";
import type { ExerciseWork } from "./exercise";
import { isTuning, resetTuning, tunedParameters } from "./tuning";

export interface Selection {
  elements: string[];
  bonds: string[];
}

export interface Message {
  text: string;
  kind: "info" | "error";
}

export type Status = "idle" | "pending" | "ok" | "error";

/** Where the open document lives on the server, when it was saved or opened from there. */
export interface SavedRef {
  id: string;
  /** The model's latest revision: what the next save is based on (a conflict check). */
  revision?: number;
  /** The revision on screen, when an older one was opened from Revisions: what Share links to. */
  opened?: number;
}

export interface EditorState {
  doc: ModelDocument;
  selection: Selection;
  library: Library;
  libraryOrder: string[];
  analysis: Analysis | null;
  analysisStatus: Status;
  result: SimulationResult | null;
  /** `resultKey` of the document the shown result was computed for (see core/results.ts). */
  resultKey: string | null;
  /** Every series name the last full result had: what the plots can pick from. */
  seriesNames: string[];
  simulationStatus: Status;
  simulationError: string | null;
  /** Milliseconds from the last parameter change to the plot of its result. */
  lastLatencyMs: number | null;
  message: Message | null;
  /** The document as last opened or saved: the editor is dirty while the document differs. */
  baseline: string;
  saved: SavedRef | null;
  /** Palette type armed by a key press: the next click on the canvas places it. */
  armedType: string | null;
  /** Time of the plots' cursor, shared by every plot (and the 3D view). */
  cursorTime: number | null;
  /** Who moved the cursor last: the plots (a hover) or the 3D view (playing). */
  cursorSource: "plot" | "viewer";
  /** Series the 3D view's scene reads: a slider pull asks for them too. */
  viewerSeries: string[];
  /** The plots and the 3D view are folded away (the canvas takes the whole height). */
  plotsHidden?: boolean;
  /** History flags, copied here so that views re-render when they change. */
  canUndo: boolean;
  canRedo: boolean;
  /** What a classroom view (step player, traced equation, exercise) draws over the canvas. */
  overlay?: CanvasOverlay | null;
  /** A student's strokes and checks on the open exercise (ui/Exercise.tsx). */
  exercise?: ExerciseWork | null;
  /**
   * Opened from a share link: only tuning (parameter values, see core/tuning.ts) until "Make a
   * copy" (see ui/Share.tsx); nothing of it is dirty, drafted or saved.
   */
  readOnly?: boolean;
  /**
   * The module whose inner graph is shown instead of the model's (ui/ModuleView.tsx): the
   * module element, then the instances nested inside it, outermost first. A view only: while it
   * is open the document is not edited.
   */
  openModule?: { path: string[] } | null;
  undoLabel?: string;
  redoLabel?: string;
  /**
   * Asks the inspector to focus an element's main field (a double-click on it): `n` counts the
   * requests, so the same element asked twice is focused twice.
   */
  focusRequest?: { element: string; n: number } | null;
  /** The id of the parameter study in flight (ui/StudyPanel.tsx), so that the Stop button beside Run can stop it too. */
  studyInFlight?: string | null;
  /** The end time chosen for a new model from its slowest time constant (api/endTime.ts), shown beside the field. */
  endTimeChoice?: { t_end: number; slowest: number } | null;
  /**
   * Counts `load`s: a document opened again (the same library model, a revision of the same
   * shape) has the same analysis key as the one before, yet its analysis was cleared, so the
   * engine sync (api/sync.ts) asks again when this changes.
   */
  loads: number;
}

type Listener = () => void;

const EMPTY_SELECTION: Selection = { elements: [], bonds: [] };

/** What a newly opened document starts with: no selection, no analysis, no result. */
function derivedCleared(): Pick<EditorState, "selection" | "analysis" | "analysisStatus" | "result" | "resultKey"
  | "seriesNames" | "simulationStatus" | "simulationError"> {
  return {
    selection: EMPTY_SELECTION, analysis: null, analysisStatus: "idle", result: null, resultKey: null,
    seriesNames: [], simulationStatus: "idle", simulationError: null,
  };
}

export class EditorStore {
  private state: EditorState;
  private listeners = new Set<Listener>();
  readonly history = new History();
  private gesture: string | null = null;
  /** The document as shared, while it is open read-only: what "reset" goes back to. */
  private shared: ModelDocument | null = null;

  constructor(doc: ModelDocument = emptyDocument()) {
    this.state = {
      doc,
      library: {},
      libraryOrder: [],
      ...derivedCleared(),
      lastLatencyMs: null,
      message: null,
      baseline: serializeDocument(doc),
      saved: null,
      armedType: null,
      cursorTime: null,
      cursorSource: "plot",
      viewerSeries: [],
      canUndo: false,
      canRedo: false,
      loads: 0,
    };
  }

  getState = (): EditorState => this.state;

  subscribe = (listener: Listener): (() => void) => {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  };

  private emit(): void {
    for (const l of [...this.listeners]) l();
  }

  private historyFlags() {
    return {
      canUndo: this.history.canUndo,
      canRedo: this.history.canRedo,
      undoLabel: this.history.undoLabel,
      redoLabel: this.history.redoLabel,
    };
  }

  /** Change derived (unrecorded) state. */
  set(patch: Partial<Omit<EditorState, "doc">>): void {
    this.state = { ...this.state, ...patch };
    this.emit();
  }

  /**
   * Run a command on the document and record it. Throws what the command throws (the document
   * is then unchanged). Returns the command's extra result, if any.
   */
  apply<R = void>(label: string, command: (doc: ModelDocument) => ModelDocument | { doc: ModelDocument; result: R }): R | undefined {
    if (this.refusedInsideModule()) return undefined;
    const before = this.state.doc;
    const out = command(before);
    const [after, result] = "format" in out ? [out as ModelDocument, undefined] : [out.doc, out.result];
    if (after === before) return result;
    if (this.state.readOnly && !isTuning(before, after)) {
      this.notify("This shared model is read-only: only its parameters can be tuned. Make a copy to edit it.");
      return undefined;
    }
    const diff = diffDocuments(before, after);
    this.history.record(this.gesture ?? label, diff, this.gesture !== null);
    this.state = { ...this.state, doc: after, selection: this.prune(after, this.state.selection), ...this.historyFlags() };
    this.emit();
    return result;
  }

  /**
   * A user's edit from a form: `apply`, with a command's refusal (a CommandError: a name taken,
   * a bond still at a point) told to the user instead of thrown. False when it was refused so.
   */
  edit(label: string, command: (doc: ModelDocument) => ModelDocument): boolean {
    try {
      this.apply(label, command);
      return true;
    } catch (e) {
      if (!(e instanceof CommandError)) throw e;
      this.notify(e.message, "error");
      return false;
    }
  }

  /** Open a gesture: every change until `endGesture` is one undo step. */
  beginGesture(label: string): void {
    this.gesture = label;
    this.history.close();
  }

  endGesture(): void {
    this.gesture = null;
    this.history.close();
    this.set(this.historyFlags());
  }

  get inGesture(): boolean {
    return this.gesture !== null;
  }

  undo(): void {
    this.gesture = null;
    if (!this.history.canUndo || this.refusedInsideModule()) return;
    const doc = this.history.undo(this.state.doc);
    this.state = { ...this.state, doc, selection: this.prune(doc, this.state.selection), ...this.historyFlags() };
    this.emit();
  }

  redo(): void {
    this.gesture = null;
    if (!this.history.canRedo || this.refusedInsideModule()) return;
    const doc = this.history.redo(this.state.doc);
    this.state = { ...this.state, doc, selection: this.prune(doc, this.state.selection), ...this.historyFlags() };
    this.emit();
  }

  /**
   * Replace the document (open, new, upload): history starts afresh, derived state is dropped.
   * `baseline` is what counts as unchanged (the saved or opened form); by default the document.
   * `readOnly` opens a shared model: it can then only be tuned (see core/tuning.ts).
   */
  load(doc: ModelDocument, options: { saved?: SavedRef | null; baseline?: string; readOnly?: boolean } = {}): void {
    this.history.clear();
    this.gesture = null;
    this.shared = options.readOnly ? doc : null;
    this.state = {
      ...this.state,
      doc,
      ...derivedCleared(),
      baseline: options.baseline ?? serializeDocument(doc),
      saved: options.saved ?? null,
      armedType: null,
      cursorTime: null,
      overlay: null,
      readOnly: !!options.readOnly,
      openModule: null,
      loads: this.state.loads + 1,
      ...this.historyFlags(),
    };
    this.emit();
  }

  /** Whether the inner graph of a module is shown; then edits are refused, with a message. */
  private refusedInsideModule(): boolean {
    const open = this.state.openModule;
    if (!open) return false;
    this.notify(`Inside ${open.path.join(" › ")} nothing is edited: press Esc to go back to the model.`);
    return true;
  }

  /**
   * Show the inner graph of a module: `path` is the module element, then the instances nested
   * inside it. The model's selection is cleared (so no key acts on what cannot be seen).
   */
  openModuleView(path: string[]): void {
    if (path.length === 0) return;
    this.gesture = null;
    this.set({ openModule: { path: [...path] }, selection: EMPTY_SELECTION, armedType: null });
  }

  /** Go back out of the opened module: `levels` levels up (all the way with Infinity). */
  closeModuleView(levels = 1): void {
    const open = this.state.openModule;
    if (!open) return;
    const path = open.path.slice(0, Math.max(0, open.path.length - levels));
    if (path.length) this.set({ openModule: { path } });
    else this.set({ openModule: null, selection: { elements: [open.path[0]], bonds: [] } }); // O opens it again
  }

  /** Mark the current document as saved (no longer dirty). */
  markSaved(saved: SavedRef): void {
    this.set({ saved, baseline: serializeDocument(this.state.doc) });
  }

  /** Whether there is unsaved work: never for a shared model looked at read-only (tuning it is not work to keep). */
  get dirty(): boolean {
    return !this.state.readOnly && serializeDocument(this.state.doc) !== this.state.baseline;
  }

  /** The parameters of a read-only shared model tuned away from their shared values. */
  get tuned(): string[] {
    return this.state.readOnly && this.shared ? tunedParameters(this.state.doc, this.shared) : [];
  }

  /** Put every tuned parameter of a read-only shared model back to its shared value (one undo step). */
  resetTuning(): void {
    const shared = this.shared;
    if (!this.state.readOnly || !shared) return;
    this.gesture = null;
    this.apply("Reset to the shared values", (d) => resetTuning(d, shared));
  }

  select(selection: Partial<Selection>): void {
    const next = { elements: selection.elements ?? [], bonds: selection.bonds ?? [] };
    const cur = this.state.selection;
    if (same(cur.elements, next.elements) && same(cur.bonds, next.bonds)) return;
    this.set({ selection: next });
  }

  /** Select an element and ask the inspector to focus its main field (a double-click on it). */
  inspect(id: string): void {
    this.select({ elements: [id] });
    this.set({ focusRequest: { element: id, n: (this.state.focusRequest?.n ?? 0) + 1 } });
  }

  /**
   * Entering presenter mode: what was selected (or armed, or mid-gesture) in the editor is not
   * carried onto the projector, where nothing is edited.
   */
  startPresenting(): void {
    this.gesture = null;
    this.set({ selection: EMPTY_SELECTION, armedType: null, openModule: null });
  }

  selectAll(): void {
    const { doc } = this.state;
    this.select({ elements: doc.elements.map((e) => e.id), bonds: doc.bonds.map((b) => b.id) });
  }

  /** Drop selected ids that no longer exist. */
  private prune(doc: ModelDocument, sel: Selection): Selection {
    const els = new Set(doc.elements.map((e) => e.id));
    const bonds = new Set(doc.bonds.map((b) => b.id));
    const elements = sel.elements.filter((id) => els.has(id));
    const bs = sel.bonds.filter((id) => bonds.has(id));
    return elements.length === sel.elements.length && bs.length === sel.bonds.length ? sel : { elements, bonds: bs };
  }

  notify(text: string, kind: Message["kind"] = "info"): void {
    this.set({ message: { text, kind } });
  }
}

function same(a: string[], b: string[]): boolean {
  return a.length === b.length && a.every((x, i) => x === b[i]);
}
