import { memo, useCallback, useEffect, useMemo, useState } from "react";
import { classesApi } from "../api/classes";
import { classroomApi } from "../api/classroom";
import { openedAssignment, secondsSince } from "../core/assignment";
import { currentChecks, exerciseOverlay, isExercise, setExercise, strokesToCheck, toggleStroke, type ExerciseWork } from "../core/exercise";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";
import "./classroom.css";

/**
 * Exercises. A teacher ticks "Exercise" (an undoable edit of the document's layout); whoever opens
 * the model then sees the graph without strokes, places them by clicking bond ends (again to take
 * one away), and Check marks each wrong stroke on the canvas with the server's reason (any valid
 * assignment that honours the preferences is right, not only SCAP's); bonds still without a
 * stroke are listed as open, with what the strokes placed already force there.
 * "Show the answer" leaves the exercise for this session without changing the document.
 */
export const Exercise = memo(function Exercise({ store }: { store: EditorStore }) {
  // Only what the panel shows: a slider pull (a parameter change) does not redraw it.
  const { bondCount, flagged, name, savedId, overlay, analysisOk } = useEditorSelector(store, (s) => ({
    bondCount: s.doc.bonds.length,
    flagged: isExercise(s.doc),
    name: s.doc.name,
    savedId: s.saved?.id ?? "",
    overlay: s.overlay,
    analysisOk: !!s.analysis,
  }));
  const [busy, setBusy] = useState(false);
  const [error, setError] = useState<string | null>(null);
  const [submitted, setSubmitted] = useState<string | null>(null);

  // A document opened (or marked) as an exercise starts afresh; unmarking ends it. The work is
  // kept in the store, so it outlives this panel (presenter mode shows another one).
  const docKey = `${name}|${savedId}|${flagged}`;
  const kept = useEditorSelector(store, (s) => s.exercise);
  const work: ExerciseWork = useMemo(
    () => (kept?.key === docKey ? kept : { key: docKey, solving: flagged, strokes: {}, checks: null }),
    [kept, docKey, flagged],
  );
  const { solving, strokes, checks } = work;
  const update = useCallback(
    (change: (w: ExerciseWork) => Partial<ExerciseWork>) => {
      const k = store.getState().exercise;
      const w = k?.key === docKey ? k : { key: docKey, solving: isExercise(store.getState().doc), strokes: {}, checks: null };
      store.set({ exercise: { ...w, ...change(w) } });
    },
    [store, docKey],
  );
  useEffect(() => {
    setError(null);
    setSubmitted(null);
  }, [docKey]);

  // While solving, the canvas shows the student's strokes (and keeps showing them).
  useEffect(() => {
    if (solving && flagged) store.set({ overlay: exerciseOverlay(strokes, checks) });
    else if (store.getState().overlay?.mode === "exercise") store.set({ overlay: null });
  }, [solving, flagged, strokes, checks, store, overlay?.mode]);

  // Clicks on bond ends (drawn by the canvas while the overlay is editable).
  useEffect(() => {
    if (!solving || !flagged) return;
    const onClick = (e: MouseEvent) => {
      const end = (e.target as Element | null)?.closest?.("[data-bond-end]");
      if (!end) return;
      const bond = end.getAttribute("data-bond-id")!;
      const which = end.getAttribute("data-bond-end") as "from" | "to";
      update((w) => ({ strokes: toggleStroke(w.strokes, bond, which) }));
    };
    document.addEventListener("click", onClick);
    return () => document.removeEventListener("click", onClick);
  }, [solving, flagged, update]);

  const check = async () => {
    setBusy(true);
    setError(null);
    try {
      const d = store.getState().doc;
      // An exercise opened from a class assignment: the Check is a submission, graded by the
      // server on the assigned revision and shown on the teacher's dashboard.
      const assigned = openedAssignment(store);
      if (assigned?.kind === "exercise") {
        const r = await classesApi.submit(assigned.id, strokesToCheck(d, strokes), secondsSince(assigned));
        update(() => ({ checks: r.result.checks }));
        setSubmitted(assigned.title);
      } else {
        const r = await classroomApi.check(d, strokesToCheck(d, strokes));
        update(() => ({ checks: r.checks }));
      }
    } catch (e) {
      setError((e as Error).message);
    } finally {
      setBusy(false);
    }
  };

  const shown = currentChecks(checks, strokes);
  // open: no stroke yet (with what the student's strokes already force there); wrong: against them
  const wrong = (shown ?? []).filter((c) => !c.correct && c.status !== "open");
  const open = (shown ?? []).filter((c) => c.status === "open");
  const right = (shown ?? []).filter((c) => c.correct).length;
  const placed = Object.keys(strokes).length;
  return (
    <section className="bs-exercise" data-testid="exercise" data-solving={solving && flagged ? "true" : "false"}>
      <h3>
        Exercise{" "}
        <label className="bs-muted bs-exercise-flag" title="Whoever opens this model places the causal strokes by hand (saved with the model)">
          <input
            type="checkbox"
            data-testid="exercise-flag"
            checked={flagged}
            onChange={(e) => {
              const on = e.target.checked;
              store.apply(on ? "Mark as exercise" : "Unmark exercise", (d) => setExercise(d, on));
            }}
          />{" "}
          students place the strokes
        </label>
      </h3>
      {flagged && solving && (
        <>
          <p className="bs-muted">
            Click the end of a bond where its causal stroke belongs (click again to take it away). {placed} of {bondCount} placed.
          </p>
          <div className="bs-exercise-actions">
            <button type="button" className="bs-primary" data-testid="exercise-check" disabled={busy || !analysisOk} onClick={() => void check()}>
              Check
            </button>
            <button type="button" data-testid="exercise-clear" disabled={placed === 0} onClick={() => update(() => ({ strokes: {}, checks: null }))}>
              Clear
            </button>
            <button type="button" data-testid="exercise-answer" title="Show SCAP's strokes (the document is not changed)" onClick={() => update(() => ({ solving: false }))}>
              Show the answer
            </button>
          </div>
          {error && <p className="bs-error">{error}</p>}
          {submitted !== null && (
            <p className="bs-muted" data-testid="exercise-submitted">
              Sent to your teacher ({submitted}).
            </p>
          )}
          {shown && (
            <p className={`bs-exercise-score ${wrong.length ? "bad" : "ok"}`} data-testid="exercise-score" data-correct={right} data-total={bondCount}>
              {wrong.length === 0 && right === bondCount ? "All strokes right." : `${right} of ${bondCount} right.`}
            </p>
          )}
          {open.length > 0 && (
            <details className="bs-exercise-open" data-testid="exercise-open" data-count={open.length}>
              <summary>
                {open.length} still open
              </summary>
              <ul>
                {open.map((c) => (
                  <li key={c.bond}>
                    <button type="button" data-testid={`open-${c.bond}`} onClick={() => store.select({ bonds: [c.bond] })}>
                      <b>{c.bond}</b> {c.reason}
                    </button>
                  </li>
                ))}
              </ul>
            </details>
          )}
          {wrong.length > 0 && (
            <ul className="bs-exercise-wrong">
              {wrong.map((c) => (
                <li key={c.bond}>
                  <button type="button" data-testid={`check-${c.bond}`} data-correct="false" onClick={() => store.select({ bonds: [c.bond] })}>
                    <b>{c.bond}</b> {c.reason}
                  </button>
                </li>
              ))}
            </ul>
          )}
        </>
      )}
      {flagged && !solving && (
        <button type="button" data-testid="exercise-restart" onClick={() => update(() => ({ solving: true, strokes: {}, checks: null }))}>
          Try the exercise
        </button>
      )}
    </section>
  );
});
