import type { ReactNode } from "react";

/**
 * A modal dialog: the shade behind it (a click there closes it), the box with its title, what
 * else the header holds (`aside`), and the Close button. The title is React content, so names in
 * it are text. Escape is the caller's (`useEscape`), which also knows what else it closes.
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
  /** `data-*` attributes of the box (without the prefix). */
  data?: Record<string, string | number>;
  aside?: ReactNode;
  onClose: () => void;
  children: ReactNode;
}) {
  const attributes = Object.fromEntries(Object.entries(data ?? {}).map(([k, v]) => [`data-${k}`, v]));
  return (
    <div className="bs-modal-back" onClick={onClose}>
      <div className={`bs-modal ${className}`.trim()} role="dialog" aria-label={label} data-testid={testId} {...attributes} onClick={(e) => e.stopPropagation()}>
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
