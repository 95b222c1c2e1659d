import katex from "katex";
import "katex/dist/katex.min.css";
import { memo, useMemo } from "react";
import type { EditorStore } from "../core/store";
import { BondUses, TracedEquationView } from "./EquationTrace";
import { useEditorSelector } from "./hooks";

const NONE: never[] = [];

function tex(latex: string): string {
  return katex.renderToString(latex, { throwOnError: false, displayMode: true, output: "html" });
}

/**
 * The state equations (and the definitions they use) from the analysis, typeset with KaTeX.
 * While a student solves an exercise they are hidden: they follow from the strokes being asked for.
 */
export const Equations = memo(function Equations({ store }: { store: EditorStore }) {
  const { analysis, solving } = useEditorSelector(store, (s) => ({ analysis: s.analysis, solving: s.overlay?.mode === "exercise" }));
  const eqs = solving ? NONE : (analysis?.equations ?? NONE);
  const defs = solving ? NONE : (analysis?.definitions ?? NONE);
  const html = useMemo(() => ({ eqs: eqs.map((e) => tex(e.latex)), defs: defs.map((d) => tex(d.latex)) }), [eqs, defs]);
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
      {eqs.map((e, i) => (
        <TracedEquationView key={e.state} store={store} equation={e} html={html.eqs[i]} />
      ))}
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
