/**
 * Editor commands as data: each with its label, the keys that run it and what it does. The
 * toolbar, the keyboard handler and the help overlay all read this one list.
 */

import { copyItems, deleteItems, GRID, moveElements, pasteItems, reverseBonds, type Clipboard } from "./commands";
import { findElement } from "./document";
import { isModule } from "./modules";
import type { EditorStore } from "./store";

/** What an action may reach besides the store: the canvas view and the document operations. */
export interface ActionContext {
  store: EditorStore;
  /** Fit the whole graph in view. */
  fitView?: () => void;
  zoomIn?: () => void;
  zoomOut?: () => void;
  toggleHelp?: () => void;
  /** Show or hide the plots and the 3D view (the canvas then takes the whole height). */
  togglePlots?: () => void;
  save?: () => void;
  newDocument?: () => void;
  clipboard: { current: Clipboard | null };
}

/** A key binding: `key` is KeyboardEvent.key (case-insensitive for letters). */
export interface KeyBinding {
  key: string;
  mod?: boolean; // Ctrl, or Cmd on macOS
  shift?: boolean;
}

export interface Action {
  id: string;
  label: string;
  keys: KeyBinding[];
  /** Whether the action can run now. */
  enabled?: (ctx: ActionContext) => boolean;
  run: (ctx: ActionContext) => void;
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

const hasSelection = ({ store }: ActionContext) => {
  const s = store.getState().selection;
  return s.elements.length > 0 || s.bonds.length > 0;
};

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

const hasElements = ({ store }: ActionContext) => store.getState().selection.elements.length > 0;

/** The one selected element when it is a module (and no module is open), else null. */
function selectedModule(store: EditorStore): string | null {
  const { doc, selection, library, openModule } = store.getState();
  if (openModule || selection.elements.length !== 1 || selection.bonds.length > 0) return null;
  const el = findElement(doc, selection.elements[0]);
  return el && isModule(el, library) ? el.id : null;
}

export const ACTIONS: Action[] = [
  {
    id: "undo",
    label: "Undo",
    keys: [{ key: "z", mod: true, shift: false }],
    enabled: ({ store }) => store.getState().canUndo,
    run: ({ store }) => store.undo(),
  },
  {
    id: "redo",
    label: "Redo",
    keys: [
      { key: "z", mod: true, shift: true },
      { key: "y", mod: true },
    ],
    enabled: ({ store }) => store.getState().canRedo,
    run: ({ store }) => store.redo(),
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
  },
  {
    id: "reverse",
    label: "Reverse bond direction",
    keys: [{ key: "x" }],
    enabled: ({ store }) => store.getState().selection.bonds.length > 0,
    run: ({ store }) => {
      const { bonds } = store.getState().selection;
      store.apply("Reverse bond", (d) => reverseBonds(d, bonds));
    },
  },
  {
    id: "copy",
    label: "Copy",
    keys: [{ key: "c", mod: true }],
    enabled: ({ store }) => store.getState().selection.elements.length > 0,
    run: (ctx) => {
      const { doc, selection } = ctx.store.getState();
      ctx.clipboard.current = copyItems(doc, selection.elements);
    },
  },
  {
    id: "cut",
    label: "Cut",
    keys: [{ key: "x", mod: true }],
    enabled: ({ store }) => store.getState().selection.elements.length > 0,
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
    enabled: (ctx) => ctx.clipboard.current !== null,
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
    enabled: ({ store }) => selectedModule(store) !== null,
    run: ({ store }) => {
      const id = selectedModule(store);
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
    run: (ctx) => ctx.togglePlots?.(),
  },
  {
    id: "save",
    label: "Save to server",
    keys: [{ key: "s", mod: true }],
    run: (ctx) => ctx.save?.(),
  },
  {
    id: "help",
    label: "Keyboard shortcuts",
    keys: [{ key: "?" }],
    run: (ctx) => ctx.toggleHelp?.(),
  },
];

/** The action a key event runs, if any. */
export function actionForKey(e: KeyLike, actions: Action[] = ACTIONS): Action | undefined {
  return actions.find((a) => a.keys.some((b) => matches(e, b)));
}

/** Run an action if it is enabled; returns whether it ran. */
export function runAction(action: Action, ctx: ActionContext): boolean {
  if (action.enabled && !action.enabled(ctx)) return false;
  action.run(ctx);
  return true;
}
