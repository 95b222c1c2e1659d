import { memo, useEffect, useMemo, useState } from "react";
import { equationsUsing, traceOverlay, type TracedEquation } from "../core/classroom";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";
import { renderTex } from "./tex";
import "./classroom.css";

function inline(latex: string): string {
  return renderTex(latex, false);
}

/** Ids of equations as test ids and keys: `JA.p` -> `JA.p`. */
const key = (e: TracedEquation) => e.state ?? e.name ?? e.latex;

/**
 * A state equation with its terms: clicking a term highlights the bonds and elements it comes
 * from on the canvas (clicking it again, or another equation's term, moves the highlight).
 */
export const TracedEquationView = memo(function TracedEquationView({ store, equation, html }: { store: EditorStore; equation: TracedEquation; html: string }) {
  const { overlay, bond } = useEditorSelector(store, (s) => ({ overlay: s.overlay, bond: s.selection.bonds.length === 1 ? s.selection.bonds[0] : null }));
  const terms = equation.terms ?? [];
  const termHtml = useMemo(() => (equation.terms ?? []).map((t) => inline(t.latex)), [equation.terms]);
  const used = bond !== null && ((equation.bonds ?? []).includes(bond) || terms.some((t) => (t.bonds ?? []).includes(bond)));
  const traced = (t: { bonds?: string[]; elements?: string[] }) =>
    overlay?.mode === "trace" && same(overlay.bonds, t.bonds) && same(overlay.elements, t.elements);
  const toggle = (t: { bonds?: string[]; elements?: string[] }) => store.set({ overlay: traced(t) ? null : traceOverlay(t) });
  return (
    <div className={`bs-traced${used ? " uses-bond" : ""}`} data-uses-bond={used ? "true" : undefined} data-testid={`traced-${key(equation)}`}>
      <div
        className="bs-equation"
        data-testid={`equation-${key(equation)}`}
        title="Click to show on the graph what this equation comes from"
        onClick={() => toggle(equation)}
        dangerouslySetInnerHTML={{ __html: html }}
      />
      {terms.length > 1 && (
        <div className="bs-terms" aria-label="Terms">
          {terms.map((t, i) => (
            <button
              key={i}
              type="button"
              className={`bs-term${traced(t) ? " active" : ""}`}
              data-testid={`term-${key(equation)}-${i}`}
              data-bonds={(t.bonds ?? []).join(",")}
              data-elements={(t.elements ?? []).join(",")}
              title={`From ${[...(t.elements ?? []), ...(t.bonds ?? [])].join(", ")}`}
              onClick={() => toggle(t)}
              dangerouslySetInnerHTML={{ __html: termHtml[i] }}
            />
          ))}
        </div>
      )}
    </div>
  );
});

function same(a: string[] | undefined, b: string[] | undefined): boolean {
  const x = a ?? [];
  const y = b ?? [];
  return x.length === y.length && x.every((v, i) => v === y[i]);
}

/** The equations that use the bond under the pointer, or else the one selected bond. */
export const BondUses = memo(function BondUses({ store }: { store: EditorStore }) {
  const { analysis, selected } = useEditorSelector(store, (s) => ({ analysis: s.analysis, selected: s.selection.bonds.length === 1 ? s.selection.bonds[0] : null }));
  const [hovered, setHovered] = useState<string | null>(null);
  useEffect(() => {
    const over = (e: MouseEvent) => {
      const g = (e.target as Element | null)?.closest?.('g[data-testid^="bond-"]');
      setHovered(g ? g.getAttribute("data-testid")!.slice(5) : null);
    };
    document.addEventListener("mouseover", over);
    return () => document.removeEventListener("mouseover", over);
  }, []);
  const bond = hovered ?? selected;
  if (!bond || !analysis?.equations?.length) return null;
  const eqs = equationsUsing(analysis, bond);
  return (
    <p className="bs-bond-uses" data-testid="bond-uses" data-bond={bond} data-states={eqs.map(key).join(",")}>
      Bond <b>{bond}</b>{" "}
      {eqs.length === 0 ? (
        "appears in no state equation."
      ) : (
        <>
          appears in{" "}
          {eqs.map((e, i) => (
            <span key={key(e)}>
              {i > 0 && ", "}
              <span dangerouslySetInnerHTML={{ __html: inline(e.latex.split("=")[0]) }} />
            </span>
          ))}
          .
        </>
      )}
    </p>
  );
});
