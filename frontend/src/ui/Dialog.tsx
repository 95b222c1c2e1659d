import { useEffect, useRef, useState, type KeyboardEvent, type ReactNode } from "react";
import { useEscape } from "../hooks/useEscape";

/** What Tab may land on inside the box. */
const TABBABLE = 'a[href], button:not([disabled]), input:not([disabled]), select:not([disabled]), textarea:not([disabled]), [tabindex]:not([tabindex="-1"])';

/**
 * A modal dialog: the shade behind it (a click there closes it), the box with its title, what
 * else the header holds (`aside`), and the Close button. The title is React content, so names in
 * it are text.
 *
 * Escape closes it (hooks/useEscape: unless something opened inside it since, such as a rename,
 * which Escape then cancels first). The focus goes into the box as it opens (to a field of its
 * content that takes it with `autoFocus`, else to the box itself), Tab and Shift+Tab go round
 * inside it, and as it closes the focus goes back to where it was before it opened.
 */
export function Dialog({
  label,
  title,
  className = "",
  testId,
  data,
  aside,
  onClose,
  children,
}: {
  label: string;
  title: ReactNode;
  className?: string;
  testId: string;
  /** `data-*` attributes of the box (without the prefix); an undefined one is left out. */
  data?: Record<string, string | number | undefined>;
  aside?: ReactNode;
  onClose: () => void;
  children: ReactNode;
}) {
  const box = useRef<HTMLDivElement>(null);
  // Read while rendering: by the time effects run, a field's autoFocus has already taken the focus.
  const [opener] = useState(() => (typeof document === "undefined" ? null : document.activeElement));
  useEscape(onClose);
  useEffect(() => {
    // An opener that went as this opened (the Classes dialog's Dashboard button): where the focus went back to.
    const back = opener?.isConnected ? opener : document.activeElement;
    const here = box.current;
    if (here && !here.contains(document.activeElement)) here.focus();
    return () => {
      const now = document.activeElement;
      const lost = !now || now === document.body || !!here?.contains(now);
      if (lost && back instanceof HTMLElement && back.isConnected) back.focus();
    };
  }, [opener]);

  const roundTab = (e: KeyboardEvent) => {
    if (e.key !== "Tab" || !box.current) return;
    const stops = [...box.current.querySelectorAll<HTMLElement>(TABBABLE)];
    if (stops.length === 0) return;
    const [first, last] = [stops[0], stops[stops.length - 1]];
    const at = document.activeElement;
    if (e.shiftKey && (at === first || at === box.current)) {
      e.preventDefault();
      last.focus();
    } else if (!e.shiftKey && at === last) {
      e.preventDefault();
      first.focus();
    }
  };

  const attributes = Object.fromEntries(
    Object.entries(data ?? {})
      .filter(([, v]) => v !== undefined)
      .map(([k, v]) => [`data-${k}`, v]),
  );
  return (
    <div className="bs-modal-back" onClick={onClose}>
      <div
        ref={box}
        className={`bs-modal ${className}`.trim()}
        role="dialog"
        aria-modal="true"
        aria-label={label}
        tabIndex={-1}
        data-testid={testId}
        {...attributes}
        onClick={(e) => e.stopPropagation()}
        onKeyDown={roundTab}
      >
        <header>
          <h2>{title}</h2>
          {aside}
          <button type="button" onClick={onClose} aria-label="Close">
            ✕
          </button>
        </header>
        {children}
      </div>
    </div>
  );
}
