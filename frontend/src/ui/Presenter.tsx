import { memo, useEffect } from "react";
import { presenterMode } from "../core/presenterMode";
import { usePresenter } from "../hooks/usePresenter";
import "./classroom.css";

/**
 * The toolbar's Present button: presenter mode for a projector (large fonts, thick bonds and
 * strokes, the graph, equations, plots and 3D view side by side; see PresenterLayout.tsx).
 */
export const PresenterToggle = memo(function PresenterToggle() {
  const on = usePresenter();
  useEffect(() => {
    // The canvas measures its nodes again after the fonts change size.
    window.dispatchEvent(new Event("resize"));
  }, [on]);
  return (
    <button
      type="button"
      data-testid="presenter"
      aria-pressed={on}
      className={on ? "active" : ""}
      title={on ? "Back to the editor" : "For a projector: large fonts, thick lines, graph, equations, plots and 3D view side by side"}
      onClick={() => presenterMode.set(!on)}
    >
      {on ? "Presenting" : "Present"}
    </button>
  );
});
