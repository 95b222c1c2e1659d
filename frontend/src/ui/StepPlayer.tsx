import { memo, useEffect, useMemo, useState, useSyncExternalStore } from "react";
import { classroomApi } from "../api/classroom";
import type { Fix } from "../api/wire";
import { applyFix, hasFixableProblem, playerSteps, stepOverlay, stepView, type CausalStep } from "../core/classroom";
import { stepLink } from "../core/following";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";
import "./classroom.css";

const PLAY_MS = 1800;

const RULE_NAMES: Record<string, string> = {
  source: "source",
  "storage-integral": "integral causality",
  "storage-derivative": "derivative causality",
  resistor: "resistor (algebraic loop)",
  arbitrary: "free choice",
  conflict: "causal conflict",
  derivative: "derivative causality",
};

/**
 * Causality, step by step: replays the SCAP steps of the analysis. Each step highlights the
 * element it starts from and the bonds it forced (their strokes drawn one after the other), with
 * its sentence; strokes of later steps are not drawn yet. For a conflict or a derivative causality
 * it offers the server's fixes, each applied as one undoable edit.
 */
export const StepPlayer = memo(function StepPlayer({ store }: { store: EditorStore }) {
  const { analysis, exercise } = useEditorSelector(store, (s) => ({ analysis: s.analysis, exercise: s.overlay?.mode === "exercise" }));
  const steps = useMemo<CausalStep[]>(() => playerSteps(analysis), [analysis]);
  const [open, setOpen] = useState(false);
  const [index, setIndex] = useState(-1);
  const [playing, setPlaying] = useState(false);
  const view = useMemo(() => stepView(steps, index), [steps, index]);
  const active = open && view.index >= 0;

  // A new analysis (an edit) starts the replay afresh.
  useEffect(() => {
    setIndex(-1);
    setPlaying(false);
  }, [steps]);

  // Following the teacher live (ui/Follow.tsx): the teacher's step is shown, here and after each
  // new analysis; and the step shown is told (sent to the class while the teacher leads).
  const remote = useSyncExternalStore(stepLink.subscribe, stepLink.getRemote);
  useEffect(() => {
    if (remote === null || steps.length === 0) return;
    setOpen(true);
    setPlaying(false);
    setIndex(Math.max(-1, Math.min(steps.length - 1, remote)));
  }, [remote, steps]);
  useEffect(() => stepLink.show(view.index), [view.index]);

  // Draw the shown step over the canvas; clear it when the player stops.
  useEffect(() => {
    if (active) store.set({ overlay: stepOverlay(view) });
    else if (store.getState().overlay?.mode === "steps") store.set({ overlay: null });
  }, [active, view, store]);
  useEffect(() => () => void (store.getState().overlay?.mode === "steps" && store.set({ overlay: null })), [store]);

  useEffect(() => {
    if (!playing) return;
    if (index >= steps.length - 1) {
      setPlaying(false);
      return;
    }
    const t = setTimeout(() => setIndex((i) => i + 1), index < 0 ? 0 : PLAY_MS);
    return () => clearTimeout(t);
  }, [playing, index, steps.length]);

  // A student solving an exercise places the strokes; the procedure would give them away.
  if (steps.length === 0 || exercise) return null;
  const go = (i: number) => {
    setPlaying(false);
    setIndex(Math.max(-1, Math.min(steps.length - 1, i)));
  };
  const last = steps.length - 1;
  return (
    <details className="bs-steps" data-testid="causality-steps" open={open} onToggle={(e) => setOpen((e.target as HTMLDetailsElement).open)}>
      <summary>Causality, step by step ({steps.length})</summary>
      <div className="bs-player" data-testid="step-player" data-step={view.index}>
        <button type="button" data-testid="step-first" title="Back to the start (no strokes)" disabled={view.index < 0} onClick={() => go(-1)}>
          |◀
        </button>
        <button type="button" data-testid="step-prev" title="Previous step" disabled={view.index < 0} onClick={() => go(view.index - 1)}>
          ◀
        </button>
        <button
          type="button"
          data-testid="step-play"
          title={playing ? "Pause" : "Play the steps"}
          onClick={() => {
            if (playing) setPlaying(false);
            else {
              if (view.index >= last) setIndex(-1);
              setPlaying(true);
            }
          }}
        >
          {playing ? "⏸" : "▶"}
        </button>
        <button type="button" data-testid="step-next" title="Next step" disabled={view.index >= last} onClick={() => go(view.index + 1)}>
          ▶|
        </button>
        <span className="bs-player-count" data-testid="step-counter">
          {view.index < 0 ? `${steps.length} steps` : `step ${view.index + 1} of ${steps.length}`}
        </span>
      </div>
      {view.step && (
        <p className={`bs-step-sentence${view.problem ? " problem" : ""}`} data-testid="step-sentence" data-rule={view.step.rule}>
          <span className="bs-diagnostic-code">{RULE_NAMES[view.step.rule] ?? view.step.rule}</span>
          {view.step.reason}
          {(view.bonds.length > 1 || view.problem) && <span className="bs-muted"> {view.step.rule === "conflict" || view.step.rule === "derivative" ? "At fault" : "Strokes forced"}: {view.bonds.join(", ")}.</span>}
        </p>
      )}
      <ol>
        {steps.map((st) => (
          <li key={st.index}>
            <button
              type="button"
              className={`bs-step${st.index === view.index ? " current" : ""}`}
              data-testid={`step-${st.index}`}
              onClick={() => {
                go(st.index);
                store.select({ elements: st.element ? [st.element] : [], bonds: (st.bonds ?? []).map((b) => b.bond) });
              }}
            >
              <span className="bs-diagnostic-code">{st.rule}</span> {st.reason}
            </button>
          </li>
        ))}
      </ol>
      {open && hasFixableProblem(analysis) && <Fixes store={store} />}
    </details>
  );
});

/** The server's fixes for the model's conflicts and derivative causalities. */
function Fixes({ store }: { store: EditorStore }) {
  const analysis = useEditorSelector(store, (s) => s.analysis);
  const [fixes, setFixes] = useState<Fix[] | null>(null);
  const [error, setError] = useState<string | null>(null);
  useEffect(() => {
    let live = true;
    setFixes(null);
    setError(null);
    classroomApi.fixes(store.getState().doc).then(
      (f) => live && setFixes(f),
      (e) => live && setError((e as Error).message),
    );
    return () => {
      live = false;
    };
  }, [analysis, store]);
  return (
    <div className="bs-fixes" data-testid="fixes">
      <h4>Fixes</h4>
      {error && <p className="bs-error">{error}</p>}
      {fixes === null && !error && <p className="bs-muted">Asking the server…</p>}
      {fixes?.length === 0 && <p className="bs-muted">No textbook fix for this problem.</p>}
      <ul>
        {fixes?.map((f, i) => (
          <li key={i}>
            <button
              type="button"
              data-testid={`fix-${i}`}
              title={f.resolves ? "Checked: the fixed model no longer has this problem" : "The fixed model still has a problem of this kind"}
              onClick={() => {
                store.apply(`Fix: ${f.label}`, (d) => applyFix(d, f));
                store.notify(`${f.label}. Undo takes it back.`);
              }}
            >
              <b>{f.label}</b> {f.resolves ? <span className="bs-badge ok">resolves</span> : <span className="bs-badge bad">partial</span>}
              <span className="bs-muted"> {f.description}</span>
            </button>
          </li>
        ))}
      </ul>
    </div>
  );
}
