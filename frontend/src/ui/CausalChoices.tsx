import { memo, useEffect, useMemo, useState } from "react";
import { classroomApi } from "../api/classroom";
import type { AssignmentsResult } from "../api/wire";
import { applyOverrides, choiceOverlay, compareEquations, describeAssignment, type EquationLine } from "../core/causalChoices";
import type { ModelDocument } from "../core/document";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";
import { renderTex } from "./tex";
import "./causalChoices.css";

function Lines({ lines, side }: { lines: EquationLine[]; side: "current" | "other" }) {
  return (
    <ol className="bs-choice-lines" data-testid={`choice-${side}`}>
      {lines.map((l) => (
        <li
          key={l.key}
          className={l.differs ? "bs-choice-differs" : undefined}
          data-testid={`choice-${side}-line`}
          data-differs={l.differs ? "true" : "false"}
          title={l.differs ? "This line differs between the two assignments" : undefined}
          dangerouslySetInnerHTML={{ __html: renderTex(l.latex, false) }}
        />
      ))}
    </ol>
  );
}

/**
 * "Show the other valid assignments": the valid causal assignments of the model (SCAP's first),
 * stepped through with ◀ ▶; the canvas shows the chosen one's strokes (the bonds where it differs
 * lit) and its state equations stand beside the current ones, the differing lines marked. Apply
 * fixes the strokes it needs on the document (an undoable edit), so SCAP makes it from then on.
 */
export const CausalChoices = memo(function CausalChoices({ store }: { store: EditorStore }) {
  const { doc, exercise } = useEditorSelector(store, (s) => ({ doc: s.doc, exercise: s.overlay?.mode === "exercise" }));
  const [listed, setListed] = useState<{ doc: ModelDocument; result: AssignmentsResult } | null>(null);
  const [index, setIndex] = useState(0);
  const [busy, setBusy] = useState(false);
  const [error, setError] = useState<string | null>(null);
  const fresh = listed && listed.doc === doc ? listed.result : null; // an edit makes the list stale
  const chosen = fresh?.assignments[index] ?? null;

  // The canvas shows the chosen assignment while it is not the current one.
  useEffect(() => {
    if (chosen && !chosen.scap) store.set({ overlay: choiceOverlay(chosen) });
    else if (store.getState().overlay?.mode === "choices") store.set({ overlay: null });
  }, [chosen, store]);
  useEffect(() => () => void (store.getState().overlay?.mode === "choices" && store.set({ overlay: null })), [store]);

  const compared = useMemo(() => (fresh && chosen ? compareEquations(fresh.assignments[0], chosen) : null), [fresh, chosen]);
  if (exercise) return null; // the assignments are the exercise's answers

  const list = async () => {
    setBusy(true);
    setError(null);
    try {
      const d = store.getState().doc;
      const result = await classroomApi.assignments(d);
      setListed({ doc: d, result });
      setIndex(0);
    } catch (e) {
      setError((e as Error).message);
    } finally {
      setBusy(false);
    }
  };
  const count = fresh?.assignments.length ?? 0;
  return (
    <section className="bs-choices" data-testid="causal-choices">
      <h3>
        Causal assignments{" "}
        <button type="button" data-testid="choices-list" disabled={busy || doc.bonds.length === 0} onClick={() => void list()}>
          {fresh ? "List again" : "Show the other valid assignments"}
        </button>
      </h3>
      {error && <p className="bs-error">{error}</p>}
      {listed && !fresh && <p className="bs-muted">The model changed: list the assignments again.</p>}
      {fresh && count === 0 && <p className="bs-muted" data-testid="choices-none">No valid assignment: see the diagnostics.</p>}
      {fresh && count === 1 && <p className="bs-muted" data-testid="choices-one">This graph has one valid assignment: no free choice.</p>}
      {fresh && chosen && count > 1 && (
        <>
          <div className="bs-choices-step">
            <button type="button" data-testid="choices-prev" aria-label="Previous assignment" disabled={index === 0} onClick={() => setIndex(index - 1)}>
              ◀
            </button>
            <span data-testid="choices-position" data-index={index} data-count={count}>
              {describeAssignment(chosen, index, count)}
            </span>
            <button type="button" data-testid="choices-next" aria-label="Next assignment" disabled={index >= count - 1} onClick={() => setIndex(index + 1)}>
              ▶
            </button>
            <button
              type="button"
              className="bs-primary"
              data-testid="choices-apply"
              disabled={chosen.scap || !chosen.applicable}
              title={chosen.applicable ? `Fix ${Object.keys(chosen.overrides).join(", ") || "no"} stroke(s) by hand so this assignment sticks` : "A stroke it needs lies inside a module or a vector bond"}
              onClick={() => store.apply("Apply causal assignment", (d) => applyOverrides(d, chosen.overrides))}
            >
              Apply
            </button>
          </div>
          {!fresh.complete && (
            <p className="bs-muted">Only the first {count} are listed ({fresh.stopped === "budget" ? "the search ran out of time" : "the limit"}).</p>
          )}
          {compared && (
            <div className="bs-choices-compare">
              <div>
                <h4>Current</h4>
                <Lines lines={compared.current} side="current" />
              </div>
              <div>
                <h4>This assignment</h4>
                {chosen.problems.length > 0 ? (
                  <p className="bs-error">{chosen.problems.map((p) => p.message).join("; ")}</p>
                ) : (
                  <Lines lines={compared.other} side="other" />
                )}
              </div>
            </div>
          )}
        </>
      )}
    </section>
  );
});
