import { memo, useEffect, useState, useSyncExternalStore } from "react";
import { request } from "../api/client";
import { FollowChannel, followUrl, Throttle, type ChannelStatus, type FollowMessage, type FollowTeacher, type LeadMessage } from "../api/follow";
import { liveModelKey, numericParameters } from "../api/live";
import type { EngineSync } from "../api/sync";
import type { SchoolClass } from "../api/wire";
import { openedAssignment } from "../core/assignment";
import { setModelParameter } from "../core/commands";
import { readDocument } from "../core/convert";
import { stepLink } from "../core/following";
import { own } from "../core/keys";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";
import "./follow.css";

/** Slider moves and the 3D view's time: at most 20 a second each, the last always sent. */
export const MOVE_MS = 50;
/** A changed model (an edit while live): at most 4 a second. */
const OPEN_MS = 250;

export type FollowState =
  | { mode: "off" }
  | { mode: "lead"; classId: string; className: string; status: ChannelStatus; error?: string }
  | { mode: "follow"; classId: string; className: string; status: ChannelStatus; teacher: FollowTeacher | null; ended: boolean; error?: string };

/** `#follow=<class id>`: a link a teacher gives the class to follow its live session. */
export function followFragment(hash: string): string | null {
  const m = /^#follow=([A-Za-z0-9_-]{1,200})$/.exec(hash);
  return m ? m[1] : null;
}

/**
 * The editor's side of a class's live session (api/follow.ts): leading it as its teacher (what
 * the editor shows is sent: the model opened, its tuned parameters, the step player's step,
 * the 3D view's time) or following it as a student (the model opened read-only, then the
 * teacher's moves applied as they come). One at a time; the toolbar's bar shows it.
 */
export class FollowController {
  state: FollowState = { mode: "off" };
  private listeners = new Set<() => void>();
  private channel: FollowChannel | null = null;
  private stop: (() => void)[] = [];
  private store: EditorStore | null = null;
  private sync: EngineSync | null = null;

  subscribe = (l: () => void): (() => void) => {
    this.listeners.add(l);
    return () => this.listeners.delete(l);
  };

  getState = (): FollowState => this.state;

  attach(store: EditorStore, sync: EngineSync): void {
    this.store = store;
    this.sync = sync;
  }

  private set(state: FollowState): void {
    this.state = state;
    this.listeners.forEach((l) => l());
  }

  private patch(p: Partial<{ status: ChannelStatus; error: string; teacher: FollowTeacher | null; ended: boolean }>): void {
    if (this.state.mode === "off") return;
    this.set({ ...this.state, ...p } as FollowState);
  }

  /** Go live: the class follows what this editor shows until `leave()`. */
  lead(classId: string, className: string): void {
    const store = this.store;
    if (!store) return;
    this.leave();
    this.set({ mode: "lead", classId, className, status: "connecting" });
    let lastDoc = store.getState().doc;
    let modelKey = liveModelKey(lastDoc);
    let values = JSON.stringify(numericParameters(lastDoc));
    let time = store.getState().cursorTime;
    // A send that goes out clears the error shown (the last one the server answered, or why
    // the channel closed): it is about an earlier message.
    const send = (m: LeadMessage): void => {
      if (channel.send(m) && this.state.mode === "lead" && this.state.error) this.patch({ error: undefined });
    };
    const channel = new FollowChannel(followUrl(classId), {
      message: (m) => {
        if (m.type === "taken-over") this.patch({ error: "this class's live session is led from another window now" });
        else if (m.type === "error") this.patch({ error: m.detail.map((d) => d.message).join("; ") });
      },
      status: (status, reason) => this.patch(reason ? { status, error: reason } : { status }),
      opened: () => {
        // (again after a reconnection: the state as it is now)
        const s = store.getState();
        send({ type: "open", model: s.doc, name: s.doc.name, ...(s.saved ? { model_id: s.saved.id } : {}) });
        send({ type: "parameters", values: numericParameters(s.doc) });
        send({ type: "step", step: stepLink.shown });
        if (s.cursorTime !== null) send({ type: "time", t: s.cursorTime });
      },
    });
    this.channel = channel;
    const open = new Throttle<null>(OPEN_MS, () => {
      const s = store.getState();
      send({ type: "open", model: s.doc, name: s.doc.name, ...(s.saved ? { model_id: s.saved.id } : {}) });
    });
    const parameters = new Throttle<Record<string, number>>(MOVE_MS, (v) => send({ type: "parameters", values: v }));
    const times = new Throttle<number>(MOVE_MS, (t) => send({ type: "time", t }));
    const steps = new Throttle<number>(MOVE_MS, (step) => send({ type: "step", step }));
    const unsubscribe = store.subscribe(() => {
      const s = store.getState();
      if (s.doc !== lastDoc) {
        lastDoc = s.doc;
        const key = liveModelKey(s.doc);
        if (key !== modelKey) {
          modelKey = key;
          open.push(null);
        }
        const v = numericParameters(s.doc);
        const text = JSON.stringify(v);
        if (text !== values) {
          values = text;
          parameters.push(v);
        }
      }
      if (s.cursorTime !== time) {
        time = s.cursorTime;
        if (time !== null && Number.isFinite(time)) times.push(time);
      }
    });
    const unshown = stepLink.onShown((step) => steps.push(step));
    this.stop = [unsubscribe, unshown, () => [open, parameters, times, steps].forEach((t) => t.cancel())];
  }

  /** Follow the class's live session: the editor shows what its teacher shows. */
  follow(classId: string, className = ""): void {
    const store = this.store;
    if (!store) return;
    this.leave();
    this.set({ mode: "follow", classId, className, status: "connecting", teacher: null, ended: false });
    this.channel = new FollowChannel(followUrl(classId), {
      message: (m) => this.received(m),
      status: (status, reason) => this.patch(reason ? { status, error: reason } : { status }),
    });
    // A private copy made another way (Share's "Make a copy") stops following too.
    this.stop = [
      store.subscribe(() => {
        if (this.state.mode === "follow" && this.state.teacher && !store.getState().readOnly && this.opened) this.leave();
      }),
    ];
  }

  private opened = false;

  private received(m: FollowMessage): void {
    const store = this.store;
    if (!store || this.state.mode !== "follow") return;
    switch (m.type) {
      case "live":
        this.patch({ teacher: m.teacher, ended: false, error: undefined });
        return;
      case "open": {
        let doc;
        try {
          doc = readDocument(m.model);
        } catch (e) {
          this.patch({ error: `the teacher's model could not be read: ${(e as Error).message}` });
          return;
        }
        this.opened = false;
        store.load(doc, { readOnly: true });
        this.opened = true;
        this.sync?.runWhenAnalysed();
        return;
      }
      case "parameters": {
        const values = m.values;
        store.apply("Teacher's values", (d) => {
          let out = d;
          for (const [name, v] of Object.entries(values)) {
            const p = own(out.parameters, name);
            if (p && typeof p.value === "number" && p.value !== v && Number.isFinite(v)) out = setModelParameter(out, name, { value: v });
          }
          return out;
        });
        const s = store.getState();
        if (s.result || s.simulationStatus !== "idle") void this.sync?.simulate({ onlyPlotted: true });
        return;
      }
      case "step":
        stepLink.follow(m.step);
        return;
      case "time":
        store.set({ cursorTime: m.t, cursorSource: "plot" });
        return;
      case "end":
        stepLink.follow(null);
        this.patch({ ended: true });
        return;
      default:
        return;
    }
  }

  /** Stop leading (the class is told the session ended) or following (the model stays, read-only). */
  leave(): void {
    this.stop.forEach((f) => f());
    this.stop = [];
    if (this.channel && this.state.mode === "lead") this.channel.send({ type: "end" });
    this.channel?.close();
    this.channel = null;
    this.opened = false;
    stepLink.follow(null);
    if (this.state.mode !== "off") this.set({ mode: "off" });
  }

  /** Leave, keeping the teacher's model as an editable copy of one's own (unsaved until Save). */
  takePrivateCopy(): void {
    const store = this.store;
    this.leave();
    if (!store) return;
    store.set({ readOnly: false, saved: null, baseline: "" });
    store.notify(`Your private copy of ${store.getState().doc.name}: tune and edit it, then Save`);
  }
}

/** The editor's one live session (leading or following). */
export const following = new FollowController();

/** The live session's state, for components that show differently while following. */
export function useFollowing(): FollowState {
  return useSyncExternalStore(following.subscribe, following.getState);
}

/**
 * The toolbar's bar of the live session: the teacher's "Live" with End; the student's "Follow
 * <teacher>" banner with Leave and Take a private copy. A page opened at `#follow=<class id>`
 * follows that class.
 */
export const FollowBar = memo(function FollowBar({ store, sync }: { store: EditorStore; sync: EngineSync }) {
  const state = useFollowing();
  useEffect(() => {
    following.attach(store, sync);
    const w = window as unknown as { bondstudio?: Record<string, unknown> };
    if (w.bondstudio) w.bondstudio.following = following; // for end-to-end tests and the console
    const fromHash = () => {
      const id = followFragment(window.location.hash);
      if (id) following.follow(id);
    };
    fromHash();
    window.addEventListener("hashchange", fromHash);
    return () => window.removeEventListener("hashchange", fromHash);
  }, [store, sync]);

  if (state.mode === "off") return <AssignmentGoLive store={store} />;
  const connecting = state.status !== "open" ? <span className="bs-muted"> (connecting…)</span> : null;
  if (state.mode === "lead") {
    return (
      <span className="bs-follow bs-follow-lead" data-testid="live-bar" data-status={state.status}>
        <span className="bs-live-dot" aria-hidden="true" />
        <span>
          Live in <b data-testid="live-class">{state.className || "your class"}</b>
          {connecting}
        </span>
        {state.error && <span className="bs-error" data-testid="live-error">{state.error}</span>}
        <button type="button" data-testid="live-end" title="End the live session: the class stops following" onClick={() => following.leave()}>
          End
        </button>
      </span>
    );
  }
  const who = state.teacher?.name ?? "the teacher";
  return (
    <span className="bs-follow bs-follow-student" data-testid="follow-banner" data-status={state.status} data-ended={state.ended ? "true" : "false"}>
      <span className="bs-live-dot" aria-hidden="true" />
      <span>
        {state.teacher === null ? "Waiting for the teacher to go live" : state.ended ? <>{who} ended the live session</> : <>Following <b data-testid="follow-teacher">{who}</b></>}
        {connecting}
      </span>
      {state.error && <span className="bs-error" data-testid="follow-error">{state.error}</span>}
      <button type="button" data-testid="follow-leave" title="Stop following (the model stays, read-only)" onClick={() => following.leave()}>
        Leave
      </button>
      <button type="button" className="bs-primary" data-testid="follow-copy" title="An editable copy of the model, of your own: it no longer follows" onClick={() => following.takePrivateCopy()}>
        Take a private copy
      </button>
    </span>
  );
});

/**
 * The toolbar's "Go live" while the open model is an assignment of a class one teaches (opened
 * from the Classes dialog): that class follows it.
 */
function AssignmentGoLive({ store }: { store: EditorStore }) {
  const loads = useEditorSelector(store, (s) => s.loads);
  const [klass, setKlass] = useState<SchoolClass | null>(null);
  useEffect(() => {
    const a = openedAssignment(store);
    setKlass(null);
    if (!a) return;
    let current = true;
    request<SchoolClass>("GET", `/api/classes/${encodeURIComponent(a.classId)}`).then(
      (c) => current && setKlass(c.role === "teacher" ? c : null),
      () => undefined,
    );
    return () => {
      current = false;
    };
  }, [loads, store]);
  return klass ? <GoLiveButton classId={klass.id} className={klass.name} /> : null;
}

/** A teacher's "Go live" for a class (its card in the Classes dialog): toggles leading it. */
export function GoLiveButton({ classId, className, onDone }: { classId: string; className: string; onDone?: () => void }) {
  const state = useFollowing();
  const live = state.mode === "lead" && state.classId === classId;
  return (
    <button
      type="button"
      className={live ? "" : "bs-primary"}
      data-testid="go-live"
      aria-pressed={live}
      title={live ? "End the live session" : "The students who follow see the model you open, your sliders, the step player's step and the 3D view's time"}
      onClick={() => {
        if (live) following.leave();
        else following.lead(classId, className);
        onDone?.();
      }}
    >
      {live ? "End live session" : "Go live"}
    </button>
  );
}

/** A student's "Follow" for a class (its card in the Classes dialog). */
export function FollowButton({ classId, className, onDone }: { classId: string; className: string; onDone?: () => void }) {
  const state = useFollowing();
  const on = state.mode === "follow" && state.classId === classId;
  return (
    <button
      type="button"
      data-testid="follow-class"
      aria-pressed={on}
      title="Follow the teacher's live session: the editor shows what the teacher shows"
      onClick={() => {
        if (on) following.leave();
        else following.follow(classId, className);
        onDone?.();
      }}
    >
      {on ? "Stop following" : "Follow the teacher"}
    </button>
  );
}
