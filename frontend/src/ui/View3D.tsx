import { memo, useEffect, useRef, useState } from "react";
import { api } from "../api/client";
import type { SimulationResult, ViewerState } from "../api/wire";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";

/** A session id as the editor makes them: `tab-` and 128 random bits in hex, so nobody guesses another tab's. */
export const SESSION_ID = /^tab-[0-9a-f]{32}$/;

/**
 * A new unguessable session id. `crypto.getRandomValues`, not `randomUUID`: the latter exists only
 * in a secure context, and a classroom server on a LAN is plain http.
 */
export function newViewerSession(random: Pick<Crypto, "getRandomValues"> = globalThis.crypto): string {
  const bytes = random.getRandomValues(new Uint8Array(16));
  return "tab-" + Array.from(bytes, (b) => b.toString(16).padStart(2, "0")).join("");
}

/** This tab's 3D-view session: one per tab, kept across a reload of the tab (an older, guessable id is replaced). */
export function viewerSession(storage: Pick<Storage, "getItem" | "setItem"> = window.sessionStorage): string {
  const key = "bondstudio:viewer-session";
  let id = storage.getItem(key);
  if (!id || !SESSION_ID.test(id)) {
    id = newViewerSession();
    storage.setItem(key, id);
  }
  return id;
}

/**
 * The 3D view (viser, served by the same server under /viser/) of a model that has a `scene`:
 * every new result is shown there; the plots' cursor scrubs it, and while it plays its time moves
 * the plots' cursor. `panel="minimized"` folds viser's own control panel to its title bar (presenter
 * mode: the Play button here is enough, and nothing covers the links).
 */
export const View3D = memo(function View3D({ store, panel = "open" }: { store: EditorStore; panel?: "open" | "minimized" }) {
  const { hasScene, result, cursorTime, cursorSource } = useEditorSelector(store, (s) => ({
    hasScene: !!s.doc.scene,
    result: s.result,
    cursorTime: s.cursorTime,
    cursorSource: s.cursorSource,
  }));
  const [session] = useState(() => viewerSession());
  const [open, setOpen] = useState(true);
  const [state, setState] = useState<ViewerState | null>(null);
  const [error, setError] = useState<string | null>(null);

  // Show every new result: one request at a time, the newest result next (a slider drag makes many).
  const sending = useRef(false);
  const next = useRef<SimulationResult | null>(null);
  useEffect(() => {
    if (!hasScene || !result || !open) return;
    next.current = result;
    const pump = () => {
      const r = next.current;
      if (sending.current || !r) return;
      next.current = null;
      sending.current = true;
      api
        .showInViewer(session, store.getState().doc, r)
        .then(
          (s) => {
            setState(s);
            setError(null);
            store.set({ viewerSeries: s.series });
          },
          (e) => setError((e as Error).message),
        )
        .finally(() => {
          sending.current = false;
          pump();
        });
    };
    pump();
  }, [hasScene, result, open, session, store]);

  // The plots' cursor scrubs the 3D view (at most ten times a second).
  const lastSent = useRef(0);
  useEffect(() => {
    if (!state || cursorTime === null || cursorSource !== "plot") return;
    const now = performance.now();
    if (now - lastSent.current < 100) return;
    lastSent.current = now;
    api.viewerTime(session, cursorTime).then(setState, () => undefined);
  }, [cursorTime, cursorSource, state, session]);

  // While it plays, its time moves the plots' cursor.
  useEffect(() => {
    if (!state?.playing || typeof EventSource === "undefined") return;
    const events = new EventSource(`/api/viewer/${encodeURIComponent(session)}/events`);
    events.onmessage = (ev) => {
      const s = JSON.parse(ev.data) as ViewerState;
      store.set({ cursorTime: s.time, cursorSource: "viewer" });
      if (!s.playing) {
        setState((old) => (old ? { ...old, playing: false } : old));
        events.close();
      }
    };
    return () => events.close();
  }, [state?.playing, session, store]);

  if (!hasScene) return null;
  return (
    <section className={`bs-view3d${open ? "" : " closed"}`} data-testid="view3d">
      <header>
        <strong>3D view</strong>
        {open && state && (
          <>
            <button type="button" data-testid="view3d-play" onClick={() => api.viewerPlayback(session, !state.playing).then(setState)}>
              {state.playing ? "❚❚ Pause" : "▶ Play"}
            </button>
            <a href={`/api/viewer/${session}/export?format=html`} download>
              HTML
            </a>
            <a href={`/api/viewer/${session}/export?format=viser`} download>
              .viser
            </a>
          </>
        )}
        <span className="bs-spacer" />
        <button type="button" className="bs-link" onClick={() => setOpen(!open)}>
          {open ? "hide" : "show"}
        </button>
      </header>
      {open && error && <p className="bs-error">{error}</p>}
      {open && !result && <p className="bs-muted">Run the model to see its links move.</p>}
      {open && <iframe title="3D view" data-testid="view3d-frame" src={`/viser/?session=${encodeURIComponent(session)}${panel === "minimized" ? "&panel=minimized" : ""}`} />}
    </section>
  );
});
