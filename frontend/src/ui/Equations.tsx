import "katex/dist/katex.min.css";
import { memo, useMemo, useState } from "react";
import { actionById, type ActionContext } from "../core/actions";
import type { TracedEquation } from "../core/classroom";
import { groupEquations, OPEN_GROUPS_UP_TO } from "../core/equationGroups";
import { equationLatex } from "../core/latexDocument";
import { emptyDocument } from "../core/document";
import { own } from "../core/keys";
import { describeSeries } from "../core/signals";
import type { EditorStore } from "../core/store";
import { ActionButton } from "./ActionButton";
import { BondUses, TracedEquationView } from "./EquationTrace";
import { useEditorSelector } from "../hooks/useEditor";
import { renderTex } from "./tex";
import "./exports.css";

const NONE: never[] = [];

function tex(latex: string): string {
  return renderTex(latex, true);
}

/**
 * Put text on the clipboard. `navigator.clipboard` exists only in a secure context (https or
 * localhost); a server opened over the LAN by plain http gets the old `execCommand("copy")`.
 */
export async function copyText(text: string): Promise<boolean> {
  try {
    if (navigator.clipboard && window.isSecureContext) {
      await navigator.clipboard.writeText(text);
      return true;
    }
  } catch {
    // refused (no permission): try the old way
  }
  const area = document.createElement("textarea");
  area.value = text;
  area.setAttribute("readonly", "");
  area.style.position = "fixed";
  area.style.opacity = "0";
  document.body.appendChild(area);
  area.select();
  const ok = document.execCommand?.("copy") ?? false;
  area.remove();
  return ok;
}

/** The button beside an equation that copies its LaTeX source (selecting the KaTeX copies garbled text). */
function CopyLatex({ latex, id }: { latex: string; id: string }) {
  const [done, setDone] = useState<"" | "copied" | "failed">("");
  return (
    <button
      type="button"
      className="bs-copy-latex bs-link"
      data-testid={`copy-latex-${id}`}
      data-latex={latex}
      title="Copy this equation's LaTeX"
      onClick={async () => {
        setDone((await copyText(latex)) ? "copied" : "failed");
        setTimeout(() => setDone(""), 1500);
      }}
    >
      {done === "copied" ? "copied" : done === "failed" ? "select and copy" : "copy LaTeX"}
    </button>
  );
}

/** An equation with its state's unit (where the document tells it) and its copy button. */
function Equation({ store, equation, html, unit }: { store: EditorStore; equation: TracedEquation; html: string; unit?: string | null }) {
  return (
    <div className="bs-equation-row">
      <TracedEquationView store={store} equation={equation} html={html} />
      {unit && (
        <span className="bs-muted bs-equation-unit" data-testid={`equation-unit-${equation.state ?? ""}`} title={`${equation.state ?? "the state"} is in ${unit}`}>
          [{unit}]
        </span>
      )}
      <CopyLatex latex={equationLatex(equation)} id={equation.state ?? equation.latex} />
    </div>
  );
}

/**
 * The state equations (and the definitions they use) from the analysis, typeset with KaTeX.
 * While a student solves an exercise they are hidden: they follow from the strokes being asked for.
 * A module instance's equations are grouped under one line that opens (closed on long lists).
 */
export const Equations = memo(function Equations({ store }: { store: EditorStore }) {
  const { analysis, solving, elements, bonds, observers, outputs, domain } = useEditorSelector(store, (s) => ({
    analysis: s.analysis,
    solving: s.overlay?.mode === "exercise",
    elements: s.doc.elements,
    bonds: s.doc.bonds,
    observers: s.doc.observers,
    outputs: s.doc.outputs,
    domain: s.doc.domain,
  }));
  const eqs = solving ? NONE : (analysis?.equations ?? NONE);
  const defs = solving ? NONE : (analysis?.definitions ?? NONE);
  const html = useMemo(() => ({ eqs: eqs.map((e) => tex(e.latex)), defs: defs.map((d) => tex(d.latex)) }), [eqs, defs]);
  const groups = useMemo(() => groupEquations(eqs.map((e, i) => ({ ...e, html: html.eqs[i] })), { elements }), [eqs, html, elements]);
  // each state's unit as the plots show it: an observer's own, a p or q in the model's domain
  const units = useMemo(() => describeSeries({ ...emptyDocument(), elements, bonds, observers, outputs, domain }, eqs.map((e) => e.state ?? "").filter((n) => n !== "")), [eqs, elements, bonds, observers, outputs, domain]);
  const unitOf = (e: TracedEquation) => (e.state ? own(units, e.state)?.unit : null);
  const open = eqs.length <= OPEN_GROUPS_UP_TO;
  const ctx: ActionContext = useMemo(() => ({ store, clipboard: { current: null } }), [store]);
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
      <div className="bs-equations-head">
        <h3>State equations</h3>
        {/* Exports for a paper or a slide: the graph as a figure, the equations as LaTeX. */}
        <span className="bs-exports" data-testid="exports" title="Download the graph or the equations">
          Export: <ActionButton action={actionById("export-svg")} ctx={ctx} />
          <ActionButton action={actionById("export-graph-png")} ctx={ctx} />
          <ActionButton action={actionById("export-tex")} ctx={ctx} />
        </span>
      </div>
      {eqs.length === 0 && <p className="bs-muted">No state equations yet.</p>}
      <BondUses store={store} />
      {groups.map((g) =>
        g.module === null ? (
          g.equations.map((e) => <Equation key={e.state} store={store} equation={e} html={e.html} unit={unitOf(e)} />)
        ) : (
          // A module instance's equations (its inner names carry its prefix): one line that opens.
          <details key={g.module} className="bs-equation-group" open={open} data-testid={`equations-of-${g.module}`}>
            <summary>
              {g.title} · {g.equations.length} state equation{g.equations.length === 1 ? "" : "s"}
            </summary>
            {g.equations.map((e) => (
              <Equation key={e.state} store={store} equation={e} html={e.html} unit={unitOf(e)} />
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
