/**
 * Escape closes what is on top: a dialog (Open…, Revisions, the Tour, Share) listens in the
 * capture phase and stops the key there, so the editor's own Escape (clear the selection, back
 * out of a module) does not also run underneath it.
 */

import { useEffect } from "react";

/** Call `onClose` on Escape while the calling component is mounted. */
export function useEscape(onClose: () => void): void {
  useEffect(() => {
    const onKey = (e: KeyboardEvent) => {
      if (e.key !== "Escape") return;
      e.stopPropagation();
      e.preventDefault();
      onClose();
    };
    window.addEventListener("keydown", onKey, true);
    return () => window.removeEventListener("keydown", onKey, true);
  }, [onClose]);
}
