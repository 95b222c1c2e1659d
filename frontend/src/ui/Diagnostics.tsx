import { KIND_COLOURS, KIND_LABELS } from "../canvas/flowModel";
import type { CausalKind } from "../core/geometry";
import type { EditorStore } from "../core/store";
import { memo } from "react";
import { useEditorSelector } from "./hooks";

/** The legend of bond colours. */
export function Legend() {
  const kinds: CausalKind[] = ["integral", "derivative", "conflict", "unknown"];
  return (
    <ul className="bs-legend" data-testid="legend">
      {kinds.map((k) => (
        <li key={k}>
          <svg width="34" height="14" aria-hidden>
            <line x1="2" y1="7" x2="28" y2="7" stroke={KIND_COLOURS[k]} strokeWidth="3" />
            <line x1="30" y1="1" x2="30" y2="13" stroke={KIND_COLOURS[k]} strokeWidth="3" />
          </svg>
          {KIND_LABELS[k]}
        </li>
      ))}
    </ul>
  );
}

/** Problems the analysis found; clicking one selects the elements and bonds at fault. */
export const Diagnostics = memo(function Diagnostics({ store }: { store: EditorStore }) {
  const { analysis, analysisStatus, empty } = useEditorSelector(store, (s) => ({ analysis: s.analysis, analysisStatus: s.analysisStatus, empty: s.doc.elements.length === 0 }));
  const diags = analysis?.diagnostics ?? [];
  let status = "";
  if (empty) status = "Draw a bond graph: drag elements from the palette.";
  else if (analysisStatus === "pending") status = "Analysing…";
  else if (analysisStatus === "error") status = "The server could not analyse the model.";
  else if (analysis && diags.length === 0) status = "Causality assigned: no problems.";
  return (
    <section className="bs-diagnostics" data-testid="diagnostics" data-status={analysisStatus}>
      <h3>
        Causality <span className={`bs-badge ${analysis?.ok ? "ok" : diags.length ? "bad" : ""}`}>{analysis ? (analysis.ok ? "ok" : "problems") : "—"}</span>
      </h3>
      <Legend />
      {status && <p className="bs-muted" data-testid="analysis-status">{status}</p>}
      <ul className="bs-diagnostic-list">
        {diags.map((d, i) => (
          <li key={i}>
            <button
              type="button"
              className={`bs-diagnostic severity-${d.severity}`}
              data-testid="diagnostic"
              data-code={d.code}
              onClick={() => store.select({ elements: d.elements ?? [], bonds: d.bonds ?? [] })}
            >
              <span className="bs-diagnostic-code">{d.code}</span> {d.message}
              {d.hint && <span className="bs-hint"> {d.hint}</span>}
            </button>
          </li>
        ))}
      </ul>
    </section>
  );
});
