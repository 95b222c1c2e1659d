import { useSyncExternalStore } from "react";
import type { EditorState, EditorStore } from "../core/store";

/** The editor state, re-rendering when it changes. */
export function useEditor(store: EditorStore): EditorState {
  return useSyncExternalStore(store.subscribe, store.getState);
}
