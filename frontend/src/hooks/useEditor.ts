/**
 * React's view of the editor store (core/store.ts): the whole state, or a slice of it, read with
 * `useSyncExternalStore`.
 */

import { useRef, useSyncExternalStore } from "react";
import type { EditorState, EditorStore } from "../core/store";

/** The whole editor state, re-rendering on every change (for small views only). */
export function useEditor(store: EditorStore): EditorState {
  return useSyncExternalStore(store.subscribe, store.getState);
}

/**
 * A slice of the editor state, re-rendering only when the slice changes (compared by reference,
 * or field by field for a plain object), so a slider pull does not redraw the canvas.
 */
export function useEditorSelector<T>(store: EditorStore, select: (s: EditorState) => T): T {
  const last = useRef<{ value: T } | null>(null);
  const get = () => {
    const next = select(store.getState());
    const prev = last.current;
    if (prev && shallowEqual(prev.value, next)) return prev.value;
    last.current = { value: next };
    return next;
  };
  return useSyncExternalStore(store.subscribe, get);
}

function shallowEqual(a: unknown, b: unknown): boolean {
  if (Object.is(a, b)) return true;
  if (typeof a !== "object" || typeof b !== "object" || a === null || b === null || Array.isArray(a) !== Array.isArray(b)) return false;
  const ka = Object.keys(a);
  const kb = Object.keys(b);
  if (ka.length !== kb.length) return false;
  return ka.every((k) => Object.is((a as Record<string, unknown>)[k], (b as Record<string, unknown>)[k]));
}
