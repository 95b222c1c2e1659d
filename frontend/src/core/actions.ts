/**
 * Editor commands as objects: each with its label, the keys that run it, when it is enabled (a
 * function of the editor state), what it does, and how the toolbar shows it. The toolbar, the
 * keyboard handler and the help overlay all read this one list (excalidraw's pattern): none of
 * them works out on its own whether an action can run.
 */

import { copyItems, deleteItems, GRID, moveElements, pasteItems, reverseBonds, type Clipboard } from "./commands";
import { findElement } from "./document";
import { exportEquationsTex, exportGraphPng, exportGraphSvg } from "./exportFiles";
import { isModule } from "./modules";
import type { EditorState, EditorStore } from "./store";

/** What an action may reach besides the store: the canvas view and the document operations. */
export interface ActionContext {
  store: EditorStore;
  /** Fit the whole graph in view. */
  fitView?: () => void;
  zoomIn?: () => void;
  zoomOut?: () => void;
  toggleHelp?: () => void;
  save?: () => void;
  newDocument?: () => void;
  /** Show the dialog that opens a saved or library model. */
  open?: () => void;
  /** Show the saved model's revisions. */
  revisions?: () => void;
  download?: () => void;
  /** Ask for a file to read a model from. */
  upload?: () => void;
  clipboard: { current: Clipboard | null };
}

/** A key binding: `key` is KeyboardEvent.key (case-insensitive for letters). */
export interface KeyBinding {
  key: string;
  mod?: boolean; // Ctrl, or Cmd on macOS
  shift?: boolean;
}

/** How the toolbar shows an action: its button's text and tooltip, from the editor state. */
export interface ActionButton {
  text: string | ((state: EditorState) => string);
  /** The tooltip before the keys (default: the action's label). */
  title?: (state: EditorState) => string;
  /** The button's `data-testid` (default: `action-<id>`). */
  testid?: string;
}

export interface Action {
  id: string;
  label: string;
  /** The keys that run it (none: only its button does). */
  keys: KeyBinding[];
  /** Whether the action can run now (default: always). */
  enabled?: (state: EditorState, ctx: ActionContext) => boolean;
  run: (ctx: ActionContext) => void;
  /** Shown on the toolbar (see ui/ActionButton.tsx). */
  button?: ActionButton;
}

/** The minimal keyboard event that matching needs (so tests need no DOM). */
export interface KeyLike {
  key: string;
  ctrlKey?: boolean;
  metaKey?: boolean;
  shiftKey?: boolean;
  altKey?: boolean;
}

/** Whether a key event matches a binding. Letters match either case; Shift must agree when given. */
export function matches(e: KeyLike, b: KeyBinding): boolean {
  const mod = !!(e.ctrlKey || e.metaKey);
  if (mod !== !!b.mod || e.altKey) return false;
  if (b.shift !== undefined && !!e.shiftKey !== b.shift) return false;
  return e.key.toLowerCase() === b.key.toLowerCase();
}

/** A binding as people read it: `Ctrl+Shift+Z`. */
export function describeKey(b: KeyBinding): string {
  const parts: string[] = [];
  if (b.mod) parts.push("Ctrl");
  if (b.shift) parts.push("Shift");
  const names: Record<string, string> = { " ": "Space", Delete: "Del", Backspace: "Backspace", Escape: "Esc" };
  parts.push(names[b.key] ?? (b.key.length === 1 ? b.key.toUpperCase() : b.key));
  return parts.join("+");
}

const hasSelection = ({ selection }: EditorState) => selection.elements.length > 0 || selection.bonds.length > 0;

/** Move the selected elements one grid step. */
function nudge(dx: number, dy: number) {
  return ({ store }: ActionContext) => {
    const { doc, selection } = store.getState();
    const positions: Record<string, { x: number; y: number }> = {};
    for (const id of selection.elements) {
      const p = doc.layout.elements?.[id];
      if (p) positions[id] = { x: p.x + dx * GRID, y: p.y + dy * GRID };
    }
    store.apply("Move", (d) => moveElements(d, positions));
  };
}

const hasElements = ({ selection }: EditorState) => selection.elements.length > 0;

const hasGraph = ({ doc }: EditorState) => doc.elements.length > 0;

/** The one selected element when it is a module (and no module is open), else null. */
function selectedModule({ doc, selection, library, openModule }: EditorState): string | null {
  if (openModule || selection.elements.length !== 1 || selection.bonds.length > 0) return null;
  const el = findElement(doc, selection.elements[0]);
  return el && isModule(el, library) ? el.id : null;
}

export const ACTIONS: Action[] = [
  { id: "new", label: "New model", keys: [], run: (ctx) => ctx.newDocument?.(), button: { text: "New", testid: "new" } },
  { id: "open", label: "Open a saved or library model", keys: [], run: (ctx) => ctx.open?.(), button: { text: "Open…", testid: "open" } },
  {
    id: "save",
    label: "Save to server",
    keys: [{ key: "s", mod: true }],
    run: (ctx) => ctx.save?.(),
    button: { text: "Save", title: () => "Save to the server" },
  },
  {
    id: "revisions",
    label: "Revisions of the saved model",
    keys: [],
    enabled: (s) => !!s.saved,
    run: (ctx) => ctx.revisions?.(),
    button: { text: "Revisions", testid: "revisions" },
  },
  { id: "download", label: "Download the model as a file", keys: [], run: (ctx) => ctx.download?.(), button: { text: "Download", testid: "download" } },
  { id: "upload", label: "Open a model file", keys: [], run: (ctx) => ctx.upload?.(), button: { text: "Upload", testid: "upload" } },
  {
    id: "undo",
    label: "Undo",
    keys: [{ key: "z", mod: true, shift: false }],
    enabled: (s) => s.canUndo,
    run: ({ store }) => store.undo(),
    button: { text: "↶ Undo", title: (s) => (s.undoLabel ? `Undo ${s.undoLabel}` : "Undo") },
  },
  {
    id: "redo",
    label: "Redo",
    keys: [
      { key: "z", mod: true, shift: true },
      { key: "y", mod: true },
    ],
    enabled: (s) => s.canRedo,
    run: ({ store }) => store.redo(),
    button: { text: "↷ Redo", title: (s) => (s.redoLabel ? `Redo ${s.redoLabel}` : "Redo") },
  },
  {
    id: "delete",
    label: "Delete selection",
    keys: [{ key: "Delete" }, { key: "Backspace" }],
    enabled: hasSelection,
    run: ({ store }) => {
      const { elements, bonds } = store.getState().selection;
      store.apply("Delete", (d) => deleteItems(d, elements, bonds));
    },
    button: { text: "Delete" },
  },
  {
    id: "reverse",
    label: "Reverse bond direction",
    keys: [{ key: "x" }],
    enabled: (s) => s.selection.bonds.length > 0,
    run: ({ store }) => {
      const { bonds } = store.getState().selection;
      store.apply("Reverse bond", (d) => reverseBonds(d, bonds));
    },
    button: { text: "⇄ Reverse" },
  },
  {
    id: "copy",
    label: "Copy",
    keys: [{ key: "c", mod: true }],
    enabled: hasElements,
    run: (ctx) => {
      const { doc, selection } = ctx.store.getState();
      ctx.clipboard.current = copyItems(doc, selection.elements);
    },
  },
  {
    id: "cut",
    label: "Cut",
    keys: [{ key: "x", mod: true }],
    enabled: hasElements,
    run: (ctx) => {
      const { doc, selection } = ctx.store.getState();
      ctx.clipboard.current = copyItems(doc, selection.elements);
      ctx.store.apply("Cut", (d) => deleteItems(d, selection.elements, selection.bonds));
    },
  },
  {
    id: "paste",
    label: "Paste",
    keys: [{ key: "v", mod: true }],
    enabled: (_s, ctx) => ctx.clipboard.current !== null,
    run: (ctx) => {
      const clip = ctx.clipboard.current;
      if (!clip) return;
      const pasted = ctx.store.apply("Paste", (d) => {
        const r = pasteItems(d, clip);
        return { doc: r.doc, result: r };
      });
      if (pasted) {
        ctx.store.select({ elements: pasted.elements, bonds: pasted.bonds });
        // A second paste lands further on, not on top of the first.
        ctx.clipboard.current = copyItems(pasted.doc, pasted.elements);
      }
    },
  },
  {
    id: "select-all",
    label: "Select all",
    keys: [{ key: "a", mod: true }],
    run: ({ store }) => store.selectAll(),
  },
  {
    id: "deselect",
    label: "Clear selection / cancel / back out of an opened module",
    keys: [{ key: "Escape" }],
    run: ({ store }) => {
      if (store.getState().openModule) {
        store.closeModuleView();
        return;
      }
      store.set({ armedType: null });
      store.select({});
    },
  },
  {
    id: "open-module",
    label: "Open the selected module (show its inner graph)",
    // Not Enter: the key handler takes its keys from every focused button.
    keys: [{ key: "o" }],
    enabled: (s) => selectedModule(s) !== null,
    run: ({ store }) => {
      const id = selectedModule(store.getState());
      if (id) store.openModuleView([id]);
    },
  },
  { id: "nudge-left", label: "Move selection left", keys: [{ key: "ArrowLeft" }], enabled: hasElements, run: nudge(-1, 0) },
  { id: "nudge-right", label: "Move selection right", keys: [{ key: "ArrowRight" }], enabled: hasElements, run: nudge(1, 0) },
  { id: "nudge-up", label: "Move selection up", keys: [{ key: "ArrowUp" }], enabled: hasElements, run: nudge(0, -1) },
  { id: "nudge-down", label: "Move selection down", keys: [{ key: "ArrowDown" }], enabled: hasElements, run: nudge(0, 1) },
  {
    id: "fit-view",
    label: "Fit view",
    keys: [{ key: "!", shift: true }, { key: "." }],
    run: (ctx) => ctx.fitView?.(),
    button: { text: "Fit view" },
  },
  {
    id: "zoom-in",
    label: "Zoom in",
    keys: [{ key: "+" }, { key: "=" }],
    run: (ctx) => ctx.zoomIn?.(),
  },
  {
    id: "zoom-out",
    label: "Zoom out",
    keys: [{ key: "-" }],
    run: (ctx) => ctx.zoomOut?.(),
  },
  {
    id: "toggle-plots",
    label: "Show / hide plots (canvas full height)",
    keys: [{ key: "p", shift: true }],
    run: ({ store, fitView }) => {
      store.set({ plotsHidden: !store.getState().plotsHidden });
      setTimeout(() => fitView?.(), 60); // once the canvas has its new height
    },
    button: { text: (s) => (s.plotsHidden ? "Show plots" : "Hide plots") },
  },
  {
    id: "help",
    label: "Keyboard shortcuts",
    keys: [{ key: "?" }],
    run: (ctx) => ctx.toggleHelp?.(),
    button: { text: "?" },
  },
  // Exports (core/exportFiles.ts): the graph as a figure, the equations as a LaTeX document.
  {
    id: "export-svg",
    label: "Download the bond graph as SVG (vector: strokes and labels)",
    keys: [],
    enabled: hasGraph,
    run: ({ store }) => exportGraphSvg(store.getState()),
    button: { text: "SVG", title: () => "Download the bond graph as SVG (vector: strokes and labels)" },
  },
  {
    id: "export-graph-png",
    label: "Download the bond graph as PNG",
    keys: [],
    enabled: hasGraph,
    run: ({ store }) => void exportGraphPng(store.getState()),
    button: { text: "PNG", title: () => "Download the bond graph as PNG (the SVG, drawn at twice the screen's size)" },
  },
  {
    id: "export-tex",
    label: "Download the state equations as a LaTeX document",
    keys: [],
    enabled: ({ analysis }) => (analysis?.equations?.length ?? 0) > 0,
    run: ({ store }) => exportEquationsTex(store.getState()),
    button: { text: "LaTeX", title: () => "Download the state equations as a LaTeX document (.tex)" },
  },
];

/** The action of an id (one of ACTIONS). */
export function actionById(id: string, actions: Action[] = ACTIONS): Action {
  const a = actions.find((x) => x.id === id);
  if (!a) throw new Error(`no action ${id}`);
  return a;
}

/** Whether an action can run in this state. */
export function isEnabled(action: Action, state: EditorState, ctx: ActionContext): boolean {
  return !action.enabled || action.enabled(state, ctx);
}

/** The action a key event runs, if any. */
export function actionForKey(e: KeyLike, actions: Action[] = ACTIONS): Action | undefined {
  return actions.find((a) => a.keys.some((b) => matches(e, b)));
}

/** Run an action if it is enabled; returns whether it ran. */
export function runAction(action: Action, ctx: ActionContext): boolean {
  if (!isEnabled(action, ctx.store.getState(), ctx)) return false;
  action.run(ctx);
  return true;
}
