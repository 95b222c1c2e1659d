/**
 * A toolbar button drawn from an action object (core/actions.ts): its text, tooltip (with the
 * keys that run it) and whether it is enabled all come from the action and the editor state, so
 * the toolbar never works one out by hand. Each button re-renders only when what it shows changes.
 */

import { describeKey, isEnabled, runAction, type Action, type ActionContext } from "../core/actions";
import { useEditorSelector } from "../hooks/useEditor";

export function ActionButton({ action, ctx }: { action: Action; ctx: ActionContext }) {
  const { button } = action;
  const view = useEditorSelector(ctx.store, (s) => ({
    disabled: !isEnabled(action, s, ctx),
    text: typeof button?.text === "function" ? button.text(s) : (button?.text ?? action.label),
    title: button?.title?.(s) ?? action.label,
  }));
  const keys = action.keys.map(describeKey).join(", ");
  return (
    <button
      type="button"
      data-testid={button?.testid ?? `action-${action.id}`}
      data-action={action.id}
      disabled={view.disabled || undefined}
      title={keys ? `${view.title} (${keys})` : undefined}
      onClick={() => runAction(action, ctx)}
    >
      {view.text}
    </button>
  );
}
