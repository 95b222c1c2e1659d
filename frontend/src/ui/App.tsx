import { useCallback, useEffect, useMemo, useRef, useState, type CSSProperties } from "react";
import { api } from "../api/client";
import { LiveSocket } from "../api/live";
import { EngineSync } from "../api/sync";
import { Canvas, type CanvasController } from "../canvas/Canvas";
import { ACTIONS, actionById, actionForKey, describeKey, runAction, type ActionContext } from "../core/actions";
import type { Clipboard } from "../core/commands";
import { indexLibrary, paletteKeys } from "../core/library";
import { readDraft, writeDraft } from "../core/persist";
import type { EditorStore } from "../core/store";
import { ActionButton } from "./ActionButton";
import { BottomTabs } from "./BottomTabs";
import { Diagnostics } from "./Diagnostics";
import { Dialog } from "./Dialog";
import { downloadDocument, newDocument, RevisionsDialog, saveToServer, uploadDocument } from "./Documents";
import { OpenDialog } from "./OpenDialog";
import { Equations } from "./Equations";
import { CausalChoices } from "./CausalChoices";
import { ClassesButton } from "./Classes";
import { Exercise } from "./Exercise";
import { FollowBar } from "./Follow";
import { useEditorSelector } from "../hooks/useEditor";
import { Inspector } from "./Inspector";
import { ModuleView } from "./ModuleView";
import { Palette } from "./Palette";
import { Parameters } from "./Parameters";
import { Plots } from "./Plots";
import { PresenterToggle } from "./Presenter";
import { PresenterLayout } from "./PresenterLayout";
import { usePresenter } from "../hooks/usePresenter";
import { openedFromShareLink, Share } from "./Share";
import { TourButton } from "./Tour";
import { Signals } from "./Signals";
import { stopWork } from "./StopButton";
import { ToolbarActions } from "./ToolbarActions";
import { AccountMenu, useAccount } from "./SignIn";
import { Splitter } from "./Splitter";
import { usePanelSizes } from "../hooks/usePanelSizes";
import type { PanelSizes } from "../core/panelSizes";
import "./layout.css";
import { View3D } from "./View3D";

function isTyping(target: EventTarget | null): boolean {
  const el = target as HTMLElement | null;
  if (!el) return false;
  const tag = el.tagName;
  return tag === "INPUT" || tag === "TEXTAREA" || tag === "SELECT" || el.isContentEditable;
}

function HelpOverlay({ onClose, paletteKeyList }: { onClose: () => void; paletteKeyList: [string, string][] }) {
  return (
    <Dialog label="Keyboard shortcuts" title="Keyboard shortcuts" className="bs-help" testId="help" onClose={onClose}>
      <table>
        <tbody>
          {ACTIONS.filter((a) => a.keys.length > 0).map((a) => (
            <tr key={a.id}>
              <td>{a.keys.map(describeKey).join(" or ")}</td>
              <td>{a.label}</td>
            </tr>
          ))}
          {paletteKeyList.map(([type, key]) => (
            <tr key={type}>
              <td>{key.toUpperCase()}</td>
              <td>Place {type} (then click the canvas)</td>
            </tr>
          ))}
          <tr>
            <td>Drag from an element's dot</td>
            <td>Draw a bond (power flows the way you drag)</td>
          </tr>
          <tr>
            <td>Shift+drag on the canvas</td>
            <td>Select an area; Ctrl/Shift+click adds to the selection</td>
          </tr>
          <tr>
            <td>Wheel, drag on empty canvas</td>
            <td>Zoom, pan</td>
          </tr>
        </tbody>
      </table>
    </Dialog>
  );
}

/** The kept panel sizes as the CSS variables ui/layout.css reads (none: the stylesheet's default). */
function panelVariables(sizes: PanelSizes): CSSProperties {
  const vars: Record<string, string> = {};
  for (const [name, px] of Object.entries(sizes)) vars[`--bs-${name}-size`] = `${px}px`;
  return vars as CSSProperties;
}

/** The toolbar's actions (core/actions.ts), in order: the document's, then the edits and the view's. */
const DOCUMENT_ACTIONS = ["new", "open", "save", "revisions", "download", "upload"];
const EDIT_ACTIONS = ["undo", "redo", "reverse", "delete", "fit-view", "toggle-plots", "help"];
/** Always on the toolbar, before Share, Tour and Present; the others give way to "More" on a narrow screen (ui/ToolbarActions.tsx). */
const PINNED_ACTIONS = ["open", "save"];
const GIVING_WAY = [...EDIT_ACTIONS, ...DOCUMENT_ACTIONS.filter((id) => !PINNED_ACTIONS.includes(id))];

export function App({ store }: { store: EditorStore }) {
  const account = useAccount();
  const state = useEditorSelector(store, (s) => ({
    doc: s.doc,
    message: s.message,
    saved: s.saved,
    libraryOrder: s.libraryOrder,
    baseline: s.baseline,
    plotsShown: !s.plotsHidden,
    loads: s.loads,
  }));
  const { doc, message, saved, libraryOrder, plotsShown, loads } = state;
  const presenting = usePresenter();
  const [panelSizes, resizePanel] = usePanelSizes();
  const canvas = useRef<CanvasController | null>(null);
  const clipboard = useRef<Clipboard | null>(null);
  const [help, setHelp] = useState(false);
  const [dialog, setDialog] = useState<"open" | "revisions" | null>(null);
  const [connected, setConnected] = useState<boolean | null>(null);
  const upload = useRef<HTMLInputElement>(null);
  const sync = useMemo(() => {
    const s = new EngineSync(store);
    if (typeof WebSocket !== "undefined") s.live = new LiveSocket();
    const w = window as unknown as { bondstudio?: Record<string, unknown> };
    if (w.bondstudio) w.bondstudio.sync = s; // for end-to-end tests and the console
    return s;
  }, [store]);

  // Load the element library; restore a kept draft.
  useEffect(() => {
    const draft = openedFromShareLink() ? null : readDraft(window.localStorage);
    if (draft) store.load(draft.doc, { saved: draft.saved, baseline: draft.baseline });
    // A model restored by a reload runs at once, as one opened from a share link does.
    if (draft && draft.doc.elements.length > 0) sync.runWhenAnalysed();
    api.elements().then(
      (types) => {
        const { library, order } = indexLibrary(types);
        store.set({ library, libraryOrder: order });
        setConnected(true);
      },
      (e) => {
        setConnected(false);
        store.notify(`cannot reach the server: ${(e as Error).message}`, "error");
      },
    );
    return sync.start();
  }, [store, sync]);

  // Keep the draft after every change of the document; warn before closing with unsaved changes.
  // (Written a moment after the last change, so that a slider pull does not write on every step.)
  useEffect(() => {
    const t = setTimeout(() => {
      const s = store.getState();
      if (s.readOnly) return; // a shared model looked at is not the draft of one's own work
      writeDraft(window.localStorage, { doc: s.doc, baseline: s.baseline, saved: s.saved });
    }, 200);
    return () => clearTimeout(t);
  }, [store, doc, state.baseline, saved]);
  useEffect(() => {
    const flush = () => {
      const s = store.getState();
      if (s.readOnly) return;
      writeDraft(window.localStorage, { doc: s.doc, baseline: s.baseline, saved: s.saved });
    };
    window.addEventListener("pagehide", flush);
    return () => window.removeEventListener("pagehide", flush);
  }, [store]);
  useEffect(() => {
    const onBeforeUnload = (e: BeforeUnloadEvent) => {
      if (store.dirty) {
        e.preventDefault();
        e.returnValue = "";
      }
    };
    window.addEventListener("beforeunload", onBeforeUnload);
    return () => window.removeEventListener("beforeunload", onBeforeUnload);
  }, [store]);

  // Presenter mode starts with nothing selected (a stale selection is not carried onto the projector).
  useEffect(() => {
    if (presenting) store.startPresenting();
  }, [presenting, store]);

  // Fit the view when a different document is loaded, and in its new panel on entering or leaving presenter mode.
  // (Fitted twice: the resizable panels settle their sizes after the first layout. Only the
  // document as loaded is fitted: once the user has started drawing, the view stays where it is.)
  useEffect(() => {
    const loaded = store.getState().doc;
    const fit = () => {
      const now = store.getState().doc;
      if (now === loaded && now.elements.length > 0) canvas.current?.fitView();
    };
    const timers = [setTimeout(fit, 120), setTimeout(fit, 600)];
    return () => timers.forEach(clearTimeout);
  }, [loads, presenting, store]);

  const ctx: ActionContext = useMemo(
    () => ({
      store,
      clipboard,
      fitView: () => canvas.current?.fitView(),
      zoomIn: () => canvas.current?.zoomIn(),
      zoomOut: () => canvas.current?.zoomOut(),
      toggleHelp: () => setHelp((h) => !h),
      save: () => void saveToServer(store),
      newDocument: () => newDocument(store),
      open: () => setDialog("open"),
      revisions: () => setDialog("revisions"),
      download: () => downloadDocument(store),
      upload: () => upload.current?.click(),
    }),
    [store],
  );

  const keys = useMemo(() => paletteKeys(libraryOrder), [libraryOrder]);

  // Information fades after a while; errors stay until clicked away.
  useEffect(() => {
    if (!message || message.kind !== "info") return;
    const t = setTimeout(() => store.getState().message === message && store.set({ message: null }), 6000);
    return () => clearTimeout(t);
  }, [message, store]);

  useEffect(() => {
    const onKey = (e: KeyboardEvent) => {
      if (isTyping(e.target)) return;
      const action = actionForKey(e);
      if (action) {
        e.preventDefault();
        runAction(action, ctx);
        return;
      }
      if (!e.ctrlKey && !e.metaKey && !e.altKey) {
        const type = Object.entries(keys).find(([, k]) => k === e.key.toLowerCase())?.[0];
        if (type) {
          e.preventDefault();
          store.set({ armedType: type });
        }
      }
    };
    window.addEventListener("keydown", onKey);
    return () => window.removeEventListener("keydown", onKey);
  }, [ctx, keys, store]);

  const onRun = useCallback(() => sync.simulate(), [sync]);
  const onStop = useCallback(() => stopWork(store, sync), [store, sync]);
  const closeHelp = useCallback(() => setHelp(false), []);
  const onCanvasReady = useCallback((c: CanvasController) => {
    canvas.current = c;
  }, []);
  const onTune = useCallback(() => {
    if (store.getState().result || store.getState().simulationStatus !== "idle") void sync.simulate({ onlyPlotted: true });
  }, [store, sync]);

  const button = (id: string) => <ActionButton key={id} action={actionById(id)} ctx={ctx} />;

  return (
    <div className="bs-app" style={panelVariables(panelSizes)}>
      <header className="bs-toolbar" data-testid="toolbar">
        <span className="bs-brand">BondStudio</span>
        <span className="bs-doc-name" data-testid="doc-name">
          {doc.name}
          {store.dirty && (
            <span className="bs-dirty" data-testid="dirty" title="Unsaved changes (kept in this browser)">
              ●
            </span>
          )}
        </span>
        {PINNED_ACTIONS.map(button)}
        <input
          ref={upload}
          type="file"
          accept="application/json,.json"
          hidden
          data-testid="upload-input"
          onChange={(e) => {
            const f = e.target.files?.[0];
            if (f) void uploadDocument(store, f);
            e.target.value = "";
          }}
        />
        <Share store={store} sync={sync} />
        <FollowBar store={store} sync={sync} />
        {/* Classes need accounts (students sign in to join): not on a one-person server, nor signed out on a share link. */}
        {account?.me.auth && account.me.user && <ClassesButton store={store} sync={sync} />}
        <TourButton store={store} sync={sync} />
        <PresenterToggle />
        <span className="bs-sep" />
        <ToolbarActions ids={GIVING_WAY} ctx={ctx} />
        <AccountMenu />
        {connected === false && <span className="bs-error">offline</span>}
      </header>
      {message && (
        <div className={`bs-message ${message.kind}`} data-testid="message" role="status" title="Click to close" onClick={() => store.set({ message: null })}>
          {message.text}
        </div>
      )}
      {presenting && <PresenterLayout store={store} graph={<Canvas store={store} onReady={onCanvasReady} overlay={ModuleView} />} fitGraph={ctx.fitView} onRun={onRun} onStop={onStop} onTune={onTune} />}
      {!presenting && <main className="bs-main">
        <Palette store={store} />
        <Splitter panel="palette" axis="x" sign={1} target='[data-testid="palette"]' onResize={resizePanel} label="Palette's width" />
        <div className="bs-centre">
          <Canvas store={store} onReady={onCanvasReady} overlay={ModuleView} />
          {plotsShown && <Splitter panel="bottom" axis="y" sign={-1} target='[data-testid="bottom-panel"]' onResize={resizePanel} label="Plots' height" />}
          <div className="bs-bottom" hidden={!plotsShown} data-testid="bottom-panel">
            <BottomTabs store={store} plots={<Plots store={store} onRun={onRun} onStop={onStop} />} />
            <Splitter panel="view3d" axis="x" sign={-1} target='[data-testid="view3d"]' onResize={resizePanel} label="3D view's width" />
            <View3D store={store} />
          </div>
        </div>
        <Splitter panel="side" axis="x" sign={-1} target='[data-testid="side-panel"]' onResize={resizePanel} label="Side panel's width" />
        <aside className="bs-side" data-testid="side-panel">
          <Inspector store={store} />
          <Diagnostics store={store} />
          <Exercise store={store} />
          <Equations store={store} />
          <CausalChoices store={store} />
          <Parameters store={store} onTune={onTune} />
          <Signals store={store} />
        </aside>
      </main>}
      {help && <HelpOverlay onClose={closeHelp} paletteKeyList={Object.entries(keys)} />}
      {dialog === "open" && <OpenDialog store={store} sync={sync} onClose={() => setDialog(null)} />}
      {dialog === "revisions" && <RevisionsDialog store={store} onClose={() => setDialog(null)} />}
    </div>
  );
}
