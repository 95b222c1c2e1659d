import { memo, useEffect, useState } from "react";
import "./classroom.css";

const KEY = "bondstudio:presenter";

/**
 * Presenter mode for a projector: larger fonts everywhere, thicker bonds and strokes, the
 * palette folded away. A class on the root element (so every panel follows); kept per browser.
 */
export const PresenterToggle = memo(function PresenterToggle() {
  const [on, setOn] = useState(() => typeof window !== "undefined" && window.localStorage.getItem(KEY) === "1");
  useEffect(() => {
    document.documentElement.classList.toggle("bs-presenter", on);
    window.localStorage.setItem(KEY, on ? "1" : "0");
    // The canvas measures its nodes again after the fonts change size.
    window.dispatchEvent(new Event("resize"));
  }, [on]);
  return (
    <button type="button" data-testid="presenter" aria-pressed={on} className={on ? "active" : ""} title="Large fonts and thick lines for a projector" onClick={() => setOn((v) => !v)}>
      {on ? "Presenting" : "Present"}
    </button>
  );
});
