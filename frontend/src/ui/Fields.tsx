/**
 * The form fields every panel shares (the inspector, the module inspector, the parameters and the
 * signals panel): a text field that commits on Enter or blur, and the fieldset that disables a
 * form while the model is read-only.
 */

import { useEffect, useRef, useState, type ReactNode } from "react";
import type { Diagnostic } from "../api/wire";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";

export interface FieldProps {
  label: string;
  value: string;
  unit?: string;
  testid: string;
  placeholder?: string;
  problems?: Diagnostic[];
  onCommit: (text: string) => void;
  description?: string;
  /** When it changes to a number, the field takes the focus with its text selected (a double-click on the element). */
  focusToken?: number;
}

/**
 * A text field that commits on Enter or when it loses focus (one edit, one undo step). A value
 * changed from elsewhere is shown, unless the user is typing in the field: what they typed is
 * kept (and committed) rather than overwritten (a new model's end time chosen meanwhile).
 */
export function Field({ label, value, unit, testid, placeholder, problems, onCommit, description, focusToken }: FieldProps) {
  const [text, setText] = useState(value);
  const input = useRef<HTMLInputElement>(null);
  const shown = useRef(value);
  useEffect(() => {
    const el = input.current;
    const typing = !!el && el.ownerDocument.activeElement === el && el.value !== shown.current;
    shown.current = value;
    if (!typing) setText(value);
  }, [value]);
  useEffect(() => {
    if (focusToken === undefined) return;
    input.current?.focus();
    input.current?.select();
  }, [focusToken]);
  const commit = () => {
    if (text !== value) onCommit(text);
  };
  const bad = problems && problems.length > 0;
  return (
    <label className={`bs-field${bad ? " invalid" : ""}`} title={description}>
      <span className="bs-field-label">{label}</span>
      <span className="bs-field-input">
        <input
          ref={input}
          data-testid={testid}
          value={text}
          placeholder={placeholder}
          spellCheck={false}
          onChange={(e) => setText(e.target.value)}
          onBlur={commit}
          onKeyDown={(e) => {
            if (e.key === "Enter") {
              commit();
              (e.target as HTMLInputElement).blur();
            } else if (e.key === "Escape") {
              setText(value);
            }
          }}
        />
        {unit && unit !== "-" && <span className="bs-unit">{unit}</span>}
      </span>
      {bad &&
        problems!.map((p, i) => (
          <span key={i} className="bs-field-error" data-testid={`${testid}-error`}>
            {p.message}
            {p.hint ? ` — ${p.hint}` : ""}
          </span>
        ))}
    </label>
  );
}

/**
 * A form's fields, all disabled while the model is read-only (opened from a share link: its
 * sliders tune it, "Make a copy" edits it), so that they do not look editable.
 */
export function Locked({ store, children }: { store: EditorStore; children: ReactNode }) {
  const readOnly = useEditorSelector(store, (s) => !!s.readOnly);
  return (
    <fieldset className="bs-fields" disabled={readOnly} data-locked={readOnly ? "true" : undefined} title={readOnly ? "Read-only: make a copy to edit" : undefined}>
      {children}
    </fieldset>
  );
}
