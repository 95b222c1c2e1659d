/** The editor's panel sizes as React state, read from and kept in this browser (core/panelSizes.ts). */

import { useCallback, useState } from "react";
import { clampPanel, readPanelSizes, writePanelSizes, type PanelName, type PanelSizes } from "../core/panelSizes";

const storage = (): Storage | null => (typeof window !== "undefined" ? window.localStorage : null);

/** The sizes, and `resize(name, px | null)`: a new size (clamped, kept), or null for the default. */
export function usePanelSizes(): [PanelSizes, (name: PanelName, px: number | null) => void] {
  const [sizes, setSizes] = useState<PanelSizes>(() => readPanelSizes(storage()));
  const resize = useCallback((name: PanelName, px: number | null) => {
    setSizes((old) => {
      const next = { ...old };
      if (px === null) delete next[name];
      else next[name] = clampPanel(name, px);
      writePanelSizes(storage(), next);
      return next;
    });
  }, []);
  return [sizes, resize];
}
