import "katex/dist/katex.min.css";
import { memo, useMemo } from "react";
import { groupEquations, OPEN_GROUPS_UP_TO } from "../core/equationGroups";
import type { EditorStore } from "../core/store";
import { BondUses, TracedEquationView } from "./EquationTrace";
import { useEditorSelector } from "../hooks/useEditor";
import { renderTex } from "./tex";

const NONE: never[] = [];

function tex(latex: string): string {
  return renderTex(latex, true);
}

/**
 * The state equations (and the definitions they use) from the analysis, typeset with KaTeX.
 * While a student solves an exercise they are hidden: they follow from the strokes being asked for.
 * A module instance's equations are grouped under one line that opens (closed on long lists).
 */
export const Equations = memo(function Equations({ store }: { store: EditorStore }) {
  const { analysis, solving, elements } = useEditorSelector(store, (s) => ({
    analysis: s.analysis,
    solving: s.overlay?.mode === "exercise",
    elements: s.doc.elements,
  }));
  const eqs = solving ? NONE : (analysis?.equations ?? NONE);
  const defs = solving ? NONE : (analysis?.definitions ?? NONE);
  const html = useMemo(() => ({ eqs: eqs.map((e) => tex(e.latex)), defs: defs.map((d) => tex(d.latex)) }), [eqs, defs]);
  const groups = useMemo(() => groupEquations(eqs.map((e, i) => ({ ...e, html: html.eqs[i] })), { elements }), [eqs, html, elements]);
  const open = eqs.length <= OPEN_GROUPS_UP_TO;
  if (solving) {
    return (
      <section className="bs-equations" data-testid="equations" data-hidden="exercise">
        <h3>State equations</h3>
        <p className="bs-muted">Hidden during the exercise: they follow from the causal strokes. Check your strokes, or show the answer to see them.</p>
      </section>
    );
  }
  return (
    <section className="bs-equations" data-testid="equations">
      <h3>State equations</h3>
      {eqs.length === 0 && <p className="bs-muted">No state equations yet.</p>}
      <BondUses store={store} />
      {groups.map((g) =>
        g.module === null ? (
          g.equations.map((e) => <TracedEquationView key={e.state} store={store} equation={e} html={e.html} />)
        ) : (
          // A module instance's equations (its inner names carry its prefix): one line that opens.
          <details key={g.module} className="bs-equation-group" open={open} data-testid={`equations-of-${g.module}`}>
            <summary>
              {g.title} · {g.equations.length} state equation{g.equations.length === 1 ? "" : "s"}
            </summary>
            {g.equations.map((e) => (
              <TracedEquationView key={e.state} store={store} equation={e} html={e.html} />
            ))}
          </details>
        ),
      )}
      {defs.length > 0 && (
        <details>
          <summary>Definitions ({defs.length})</summary>
          {defs.map((d, i) => (
            <div key={d.name} className="bs-equation" dangerouslySetInnerHTML={{ __html: html.defs[i] }} />
          ))}
        </details>
      )}
    </section>
  );
});
