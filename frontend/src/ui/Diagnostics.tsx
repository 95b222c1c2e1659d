import { KIND_COLOURS, KIND_LABELS } from "../canvas/flowModel";
import type { CausalKind } from "../core/geometry";
import type { EditorStore } from "../core/store";
import { memo, useState } from "react";
import type { Diagnostic } from "../api/wire";

const LIMIT = 6;

/** Order of diagnostics in the list: conflicts and other errors, then warnings, unbonded elements last. */
function rank(d: Diagnostic): number {
  if (d.code === "dangling-port") return 3;
  return d.severity === "error" ? 0 : d.severity === "warning" ? 1 : 2;
}
import { useEditorSelector } from "../hooks/useEditor";
import { StepPlayer } from "./StepPlayer";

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
  const { analysis, analysisStatus, empty, exercise } = useEditorSelector(store, (s) => ({ analysis: s.analysis, analysisStatus: s.analysisStatus, empty: s.doc.elements.length === 0, exercise: s.overlay?.mode === "exercise" }));
  // While a student solves an exercise, causal problems would give the answer away.
  const diags = (analysis?.diagnostics ?? []).filter((d) => !exercise || !/causal|causality/.test(d.code));
  const [all, setAll] = useState(false);
  // Errors first; while drawing, a long list of not-yet-bonded elements should not hide the rest.
  const ordered = [...diags].sort((a, b) => rank(a) - rank(b));
  const shown = all ? ordered : ordered.slice(0, LIMIT);
  const hidden = ordered.length - shown.length;
  let status = "";
  if (empty) status = "Draw a bond graph: drag elements from the palette.";
  else if (analysisStatus === "pending") status = "Analysing…";
  else if (analysisStatus === "error") status = "The server could not analyse the model.";
  else if (analysis && diags.length === 0) status = "Causality assigned: no problems.";
  return (
    <section className="bs-diagnostics" data-testid="diagnostics" data-status={analysisStatus}>
      <h3>
        Causality {exercise ? <span className="bs-badge">exercise</span> : <span className={`bs-badge ${analysis?.ok ? "ok" : diags.length ? "bad" : ""}`}>{analysis ? (analysis.ok ? "ok" : "problems") : "—"}</span>}
      </h3>
      <Legend />
      {status && <p className="bs-muted" data-testid="analysis-status">{status}</p>}
      <ul className="bs-diagnostic-list">
        {shown.map((d, i) => (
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
      {hidden > 0 && (
        <button type="button" className="bs-link" data-testid="diagnostics-more" onClick={() => setAll(true)}>
          … and {hidden} more
        </button>
      )}
      <StepPlayer store={store} />
    </section>
  );
});
