/** React's view of presenter mode (core/presenterMode.ts). */

import { useSyncExternalStore } from "react";
import { presenterMode, type PresenterMode } from "../core/presenterMode";

/** Whether presenter mode is on; re-renders when it changes. */
export function usePresenter(mode: PresenterMode = presenterMode): boolean {
  return useSyncExternalStore(mode.subscribe, mode.get);
}
