import { memo, useEffect, useRef, useState, type RefObject } from "react";
import { api, ApiError, passShareToViewer } from "../api/client";
import type { SimulationResult, ViewerState } from "../api/wire";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";
import { useEscape } from "../hooks/useEscape";
import "./view3d.css";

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
 * The address of the viewer page showing `session`: `/viser/?session=ID`, with `&panel=minimized`
 * to fold viser's control panel to its title bar. The id is URL-encoded (the server accepts only
 * `A-Z a-z 0-9 - _` anyway).
 */
export function viewerUrl(session: string, panel: "open" | "minimized" = "open"): string {
  return `/viser/?session=${encodeURIComponent(session)}${panel === "minimized" ? "&panel=minimized" : ""}`;
}

/**
 * The 3D view (viser, served by the same server under /viser/) of a model that has a `scene`:
 * every new result is shown there; the plots' cursor scrubs it, and while it plays its time moves
 * the plots' cursor. viser's own control panel is folded to its title bar (`panel="minimized"`,
 * the default: the Play button here is enough and nothing covers the links; a click on the title
 * bar opens it). *Enlarge* lets the view take most of the editor (Escape, a click beside it or
 * the button again return it); *Pop out* opens the same session in a window of its own, with
 * viser's panel open.
 */
export const View3D = memo(function View3D({ store, panel = "minimized" }: { store: EditorStore; panel?: "open" | "minimized" }) {
  const { hasScene, result, cursorTime, cursorSource } = useEditorSelector(store, (s) => ({
    hasScene: !!s.doc.scene,
    result: s.result,
    cursorTime: s.cursorTime,
    cursorSource: s.cursorSource,
  }));
  const [session] = useState(() => {
    // a share link's holder signed out: the page, socket and streams of the 3D view carry its pass
    // in a cookie (they send no header), set before the iframe first asks for its page
    passShareToViewer();
    return viewerSession();
  });
  const [open, setOpen] = useState(true);
  const [enlarged, setEnlarged] = useState(false);
  const frame = useRef<HTMLIFrameElement>(null);
  const [state, setState] = useState<ViewerState | null>(null);
  const [error, setError] = useState<string | null>(null);
  // A server started with BONDSTUDIO_VIEWER=0 has no 3D view: say so, and load no page (its
  // /viser/ would answer the error's JSON into the frame).
  const [viewerOff, setViewerOff] = useState(false);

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
          (e) => {
            setError((e as Error).message);
            if (e instanceof ApiError && e.problems.some((p) => p.code === "viewer-off")) setViewerOff(true);
          },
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
  const big = enlarged && open;
  return (
    <>
      <section className={`bs-view3d${open ? "" : " closed"}${big ? " bs-enlarged" : ""}`} data-testid="view3d" data-enlarged={big ? "true" : "false"}>
        <header>
          <strong>3D view</strong>
          {open && state && (
            <>
              <button type="button" data-testid="view3d-play" onClick={() => api.viewerPlayback(session, !state.playing).then(setState)}>
                {state.playing ? "❚❚" : "▶"}
                <span className="bs-long">{state.playing ? " Pause" : " Play"}</span>
              </button>
              <a className="bs-export" href={`/api/viewer/${session}/export?format=html`} download>
                HTML
              </a>
              <a className="bs-export" href={`/api/viewer/${session}/export?format=viser`} download>
                .viser
              </a>
            </>
          )}
          <span className="bs-spacer" />
          {open && (
            <>
              <button type="button" data-testid="view3d-enlarge" aria-pressed={big} aria-label={big ? "Back" : "Enlarge"} title={big ? "Back to its panel (Esc)" : "Let the 3D view take most of the editor"} onClick={() => setEnlarged(!big)}>
                {big ? "⤡" : "⤢"}
                <span className="bs-long">{big ? " Back" : " Enlarge"}</span>
              </button>
              <a href={viewerUrl(session)} target="_blank" rel="noopener" data-testid="view3d-popout" aria-label="Pop out" title="Open this 3D view in a window of its own">
                ↗<span className="bs-long"> Pop out</span>
              </a>
            </>
          )}
          <button type="button" className="bs-link" data-testid="view3d-toggle" onClick={() => setOpen(!open)}>
            {open ? "hide" : "show"}
          </button>
        </header>
        {open && error && <p className="bs-error">{error}</p>}
        {open && !result && <p className="bs-muted">Run the model to see its links move.</p>}
        {open && !viewerOff && <iframe ref={frame} title="3D view" data-testid="view3d-frame" src={viewerUrl(session, panel)} />}
      </section>
      {big && <EnlargedBackdrop frame={frame} onClose={() => setEnlarged(false)} />}
    </>
  );
});

/**
 * The shade beside the enlarged 3D view: a click on it, or Escape (in the editor or in the
 * viewer's own page, which has the keyboard once the view was clicked), returns the view to its panel.
 */
function EnlargedBackdrop({ frame, onClose }: { frame: RefObject<HTMLIFrameElement | null>; onClose: () => void }) {
  useEscape(onClose);
  useEffect(() => {
    let inner: Window | null = null;
    try {
      inner = frame.current?.contentWindow ?? null; // same origin: the app serves /viser/
    } catch {
      inner = null;
    }
    const onKey = (e: KeyboardEvent) => e.key === "Escape" && onClose();
    inner?.addEventListener("keydown", onKey);
    return () => inner?.removeEventListener("keydown", onKey);
  }, [frame, onClose]);
  return <div className="bs-view3d-backdrop" data-testid="view3d-backdrop" onClick={onClose} />;
}
