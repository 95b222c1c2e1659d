/**
 * A panel's border that can be dragged (or moved with the arrow keys once focused) to resize the
 * panel; a double-click gives it back its default size. The size is kept per browser
 * (hooks/usePanelSizes.ts).
 */

import { useRef } from "react";
import type { PanelName } from "../core/panelSizes";

/** One arrow-key press, px. */
const KEY_STEP = 16;

export function Splitter({ panel, axis, sign, target, onResize, label }: {
  panel: PanelName;
  /** "x": a vertical border dragged sideways; "y": a horizontal one dragged up and down. */
  axis: "x" | "y";
  /** +1 when dragging right (or down) grows the panel, -1 when it shrinks it. */
  sign: 1 | -1;
  /** CSS selector of the panel (its size is read when a drag starts). */
  target: string;
  onResize: (panel: PanelName, px: number | null) => void;
  label: string;
}) {
  const drag = useRef<{ from: number; size: number } | null>(null);
  const size = () => {
    const r = document.querySelector(target)?.getBoundingClientRect();
    return r ? (axis === "x" ? r.width : r.height) : 0;
  };
  const at = (e: { clientX: number; clientY: number }) => (axis === "x" ? e.clientX : e.clientY);
  return (
    <div
      className={`bs-splitter bs-splitter-${axis}`}
      role="separator"
      aria-orientation={axis === "x" ? "vertical" : "horizontal"}
      aria-label={label}
      title={`${label}: drag to resize, double-click for the default size`}
      tabIndex={0}
      data-testid={`splitter-${panel}`}
      onPointerDown={(e) => {
        e.preventDefault();
        e.currentTarget.setPointerCapture(e.pointerId);
        drag.current = { from: at(e), size: size() };
      }}
      onPointerMove={(e) => {
        const d = drag.current;
        if (d) onResize(panel, d.size + sign * (at(e) - d.from));
      }}
      onPointerUp={(e) => {
        drag.current = null;
        e.currentTarget.releasePointerCapture(e.pointerId);
      }}
      onDoubleClick={() => onResize(panel, null)}
      onKeyDown={(e) => {
        const grow = axis === "x" ? { ArrowRight: 1, ArrowLeft: -1 }[e.key] : { ArrowDown: 1, ArrowUp: -1 }[e.key];
        if (!grow) return;
        e.preventDefault();
        e.stopPropagation(); // not the editor's nudge of the selection
        onResize(panel, size() + sign * grow * KEY_STEP);
      }}
    />
  );
}
