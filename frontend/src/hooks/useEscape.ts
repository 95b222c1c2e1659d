/**
 * Escape closes what is on top: of the dialogs, menus and steps inside a dialog (renaming a saved
 * model in Open…) that listen for it, the one that started listening last. One listener, in the
 * capture phase, calls only that one and stops the key there, so neither what lies under it (the
 * dialog around a rename) nor the editor's own Escape (clear the selection, back out of a module)
 * also runs. A step inside a dialog is on top because it opens after the dialog did.
 */

import { useEffect, useRef } from "react";

/** The listening components' latest callbacks, bottom first. */
const stack: { current: () => void }[] = [];

function onKey(e: KeyboardEvent): void {
  const top = stack.at(-1);
  if (e.key !== "Escape" || !top) return;
  e.stopPropagation();
  e.preventDefault();
  top.current();
}

/** Call `onClose` on Escape while the calling component is mounted and nothing opened since listens for it. */
export function useEscape(onClose: () => void): void {
  const latest = useRef(onClose);
  useEffect(() => {
    latest.current = onClose;
  });
  useEffect(() => {
    stack.push(latest);
    if (stack.length === 1) window.addEventListener("keydown", onKey, true);
    return () => {
      stack.splice(stack.lastIndexOf(latest), 1);
      if (stack.length === 0) window.removeEventListener("keydown", onKey, true);
    };
  }, []);
}
