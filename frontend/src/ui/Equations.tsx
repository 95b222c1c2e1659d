import katex from "katex";
import "katex/dist/katex.min.css";
import { memo, useMemo } from "react";
import type { EditorStore } from "../core/store";
import { BondUses, TracedEquationView } from "./EquationTrace";
import { useEditorSelector } from "./hooks";

function tex(latex: string): string {
  return katex.renderToString(latex, { throwOnError: false, displayMode: true, output: "html" });
}

/** The state equations (and the definitions they use) from the analysis, typeset with KaTeX. */
export const Equations = memo(function Equations({ store }: { store: EditorStore }) {
  const analysis = useEditorSelector(store, (s) => s.analysis);
  const eqs = analysis?.equations ?? [];
  const defs = analysis?.definitions ?? [];
  const html = useMemo(() => ({ eqs: eqs.map((e) => tex(e.latex)), defs: defs.map((d) => tex(d.latex)) }), [eqs, defs]);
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
