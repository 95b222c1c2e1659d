/**
 * The toolbar's actions that give way on a narrow screen: as many buttons as fit, in the given
 * order, and the rest in a "More" menu drawn from the same action objects (core/actions.ts), with
 * the same test ids, tooltips and enabled state. Nothing runs off the screen and no command is
 * out of reach (1024x768 and up). The widths are measured once all are shown (the first render)
 * and the split follows the toolbar's width as the window is resized.
 */

import { memo, useCallback, useEffect, useLayoutEffect, useRef, useState } from "react";
import { actionById, type ActionContext } from "../core/actions";
import { useEscape } from "../hooks/useEscape";
import { ActionButton } from "./ActionButton";

/** Room kept for the "More" button (its 8ch text and padding) and the gap between buttons, px. */
const MORE_WIDTH = 84;
const GAP = 6;

/** How many of the buttons, of these widths, fit in `room` px (all, or as many as leave room for More). */
export function buttonsThatFit(widths: number[], room: number, gap = GAP, more = MORE_WIDTH): number {
  const total = widths.reduce((a, w) => a + w + gap, 0);
  if (total <= room) return widths.length;
  let used = more;
  let n = 0;
  for (const w of widths) {
    if (used + w + gap > room) break;
    used += w + gap;
    n++;
  }
  return n;
}

function MoreMenu({ ids, ctx, onClose }: { ids: string[]; ctx: ActionContext; onClose: () => void }) {
  useEscape(onClose);
  const menu = useRef<HTMLDivElement>(null);
  useEffect(() => {
    const away = (e: PointerEvent) => {
      if (!menu.current?.parentElement?.contains(e.target as Node)) onClose();
    };
    document.addEventListener("pointerdown", away, true);
    return () => document.removeEventListener("pointerdown", away, true);
  }, [onClose]);
  return (
    // A click on an item runs its action (its own handler), then the menu closes.
    <div ref={menu} className="bs-more-menu" role="menu" data-testid="more-menu" onClick={onClose}>
      {ids.map((id) => (
        <ActionButton key={id} action={actionById(id)} ctx={ctx} />
      ))}
    </div>
  );
}

export const ToolbarActions = memo(function ToolbarActions({ ids, ctx }: { ids: string[]; ctx: ActionContext }) {
  const host = useRef<HTMLDivElement>(null);
  const widths = useRef(new Map<string, number>());
  const [shown, setShown] = useState(ids.length);
  const [open, setOpen] = useState(false);
  const close = useCallback(() => setOpen(false), []);

  useLayoutEffect(() => {
    const el = host.current;
    if (!el) return;
    const measure = () => {
      for (const b of el.querySelectorAll<HTMLElement>(":scope > [data-action]")) widths.current.set(b.dataset.action!, b.offsetWidth);
      const known = ids.map((id) => widths.current.get(id) ?? 90);
      setShown(buttonsThatFit(known, el.clientWidth));
    };
    measure();
    if (typeof ResizeObserver === "undefined") return;
    const ro = new ResizeObserver(measure);
    ro.observe(el);
    return () => ro.disconnect();
  }, [ids]);

  const rest = ids.slice(shown);
  return (
    <div ref={host} className="bs-toolbar-actions" data-testid="toolbar-actions" data-shown={shown}>
      {ids.slice(0, shown).map((id) => (
        <ActionButton key={id} action={actionById(id)} ctx={ctx} />
      ))}
      {rest.length > 0 && (
        <span className="bs-more">
          <button type="button" data-testid="more" aria-haspopup="menu" aria-expanded={open} title={`More: ${rest.map((id) => actionById(id).label).join(", ")}`} onClick={() => setOpen((o) => !o)}>
            More ▾
          </button>
          {open && <MoreMenu ids={rest} ctx={ctx} onClose={close} />}
        </span>
      )}
    </div>
  );
});
