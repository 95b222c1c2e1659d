import { memo, useCallback, useEffect, useRef, useState } from "react";
import { studiesApi, type PowerView as PowerViewData } from "../api/studies";
import { resultKey } from "../core/results";
import type { SimulationResult } from "../api/wire";
import type { EditorStore } from "../core/store";
import { balanceOk, balanceText, POWER_ROLES, ROLE_LABELS, shortNumber, sortPowerRows } from "../core/study";
import { useEditorSelector } from "../hooks/useEditor";
import { ChartView } from "./Plots";
import "./power-study.css";

/** Energies in J and powers in W, as the table shows them. */
function joules(v: number | null | undefined): string {
  return v === null || v === undefined ? "–" : shortNumber(v, 3);
}

/**
 * The power view of the open model (Fig. 11 of the paper, for any model): what the sources put
 * in, what an NCTF draws from outside, the rate of change of the stored energy and the resistors'
 * loss over time, each element's power, the energies over the run by element and role, and the
 * balance error. Computed by `POST /api/power` when the view opens and again after the model
 * changes (a parameter pull), the newest answer shown.
 */
export const PowerView = memo(function PowerView({ store }: { store: EditorStore }) {
  const { doc, empty, analysisOk, cursorTime, cursorSource } = useEditorSelector(store, (s) => ({
    doc: s.doc,
    empty: s.doc.elements.length === 0,
    analysisOk: s.analysis?.ok ?? null,
    cursorTime: s.cursorTime,
    cursorSource: s.cursorSource,
  }));
  const [view, setView] = useState<PowerViewData | null>(null);
  const [viewKey, setViewKey] = useState<string | null>(null);
  const [status, setStatus] = useState<"idle" | "pending" | "ok" | "error">("idle");
  const [error, setError] = useState<string | null>(null);
  const [seq, setSeq] = useState(0);
  const running = useRef<AbortController | null>(null);
  const key = resultKey(doc);

  const compute = useCallback(async () => {
    const d = store.getState().doc;
    running.current?.abort();
    const ctl = new AbortController();
    running.current = ctl;
    setStatus("pending");
    try {
      const v = await studiesApi.power(d, {}, ctl.signal);
      if (ctl.signal.aborted) return;
      setView(v);
      setViewKey(resultKey(d));
      setSeq((n) => n + 1);
      setStatus("ok");
      setError(null);
    } catch (e) {
      if (ctl.signal.aborted) return;
      setStatus("error");
      setError((e as Error).message);
    }
  }, [store]);

  // Compute when the view opens and after every change of what the result depends on.
  useEffect(() => {
    if (empty || analysisOk === false) return;
    const t = setTimeout(() => void compute(), viewKey === null ? 0 : 400);
    return () => clearTimeout(t);
  }, [key, empty, analysisOk]); // eslint-disable-line react-hooks/exhaustive-deps
  useEffect(() => () => running.current?.abort(), []);

  const asResult = (series: Record<string, (number | null)[]>): SimulationResult | null => (view ? { t: view.t, series } : null);
  const roles = asResult(view?.series ?? {});
  const elements = asResult(view?.elements ?? {});
  const rows = view ? sortPowerRows(view.table) : [];
  const totals = view?.totals;
  const rel = totals?.relative_error ?? null;
  const onCursor = (t: number | null) => {
    if (t !== null && t !== store.getState().cursorTime) store.set({ cursorTime: t, cursorSource: "plot" });
  };
  const viewerTime = cursorSource === "viewer" ? cursorTime : null;

  return (
    <section className="bs-power" data-testid="power-view" data-status={status}>
      <header className="bs-plots-bar">
        <button type="button" className="bs-primary" data-testid="power-run" onClick={() => void compute()} disabled={empty}>
          ▶ Compute
        </button>
        <span className="bs-muted" data-testid="power-status">
          {status === "pending" ? "Computing the power view…" : view ? `${view.t.length} points, t = 0…${shortNumber(view.t[view.t.length - 1])} s` : empty ? "An empty model has no power to show." : analysisOk === false ? "Fix the model's errors first." : ""}
        </span>
        {view && viewKey !== key && status !== "pending" && (
          <span className="bs-stale" data-testid="power-stale">
            out of date
          </span>
        )}
      </header>
      {status === "error" && (
        <p className="bs-error" data-testid="power-error">
          {error}
        </p>
      )}
      {view && totals && (
        <>
          <p className={`bs-balance ${balanceOk(rel) ? "ok" : "bad"}`} data-testid="power-balance" data-relative-error={rel ?? ""}>
            {balanceText(rel)}
            <span className="bs-muted">
              {" "}
              (supplied {joules(totals.supplied)} J − stored {joules(totals.stored)} J − dissipated {joules(totals.dissipated)} J = {joules(totals.balance_error)} J)
            </span>
          </p>
          <div className="bs-power-body">
            <div className="bs-power-plots">
              <div className="bs-plot-head">
                <strong>Power by role (W)</strong>
              </div>
              {roles && (
                <ChartView plot={{ title: "Power by role", signals: [...POWER_ROLES] }} result={roles} index={0} seq={seq} height={190} testid="power-chart" viewerTime={viewerTime} onCursor={onCursor} />
              )}
              <div className="bs-plot-head">
                <strong>Power of each element (W)</strong>
              </div>
              {elements && (
                <ChartView plot={{ title: "Power of each element", signals: Object.keys(view.elements) }} result={elements} index={1} seq={seq} height={170} testid="power-elements-chart" viewerTime={viewerTime} onCursor={onCursor} />
              )}
            </div>
            <div className="bs-power-table-wrap">
              <table className="bs-power-table" data-testid="power-table">
                <thead>
                  <tr>
                    <th>element</th>
                    <th>role</th>
                    <th title="Energy through the element over the run, in the sense of its role (storage: its change)">energy (J)</th>
                    <th title="Largest magnitude of its power">peak power (W)</th>
                    <th title="Storage: stored energy at the start and at the end of the run">start → end (J)</th>
                  </tr>
                </thead>
                <tbody>
                  {rows.map((r) => (
                    <tr key={r.element} data-testid={`power-row-${r.element}`} data-role={r.role} className={`role-${r.role}`}>
                      <td>{r.element}</td>
                      <td>{r.role}</td>
                      <td className="num">{joules(r.energy)}</td>
                      <td className="num">{joules(r.peak_power)}</td>
                      <td className="num">{r.role === "stored" ? `${joules(r.energy_start)} → ${joules(r.energy_end)}` : ""}</td>
                    </tr>
                  ))}
                </tbody>
                <tfoot>
                  {POWER_ROLES.map((role) => (
                    <tr key={role} data-testid={`power-total-${role}`}>
                      <th colSpan={2}>{ROLE_LABELS[role]}</th>
                      <td className="num">{joules(totals[role])}</td>
                      <td colSpan={2} />
                    </tr>
                  ))}
                  <tr className="bs-balance-row">
                    <th colSpan={2}>balance error</th>
                    <td className="num" data-testid="power-balance-error">
                      {joules(totals.balance_error)}
                    </td>
                    <td colSpan={2} className="bs-muted">
                      {rel === null ? "" : `${shortNumber(rel, 3)} of the input`}
                    </td>
                  </tr>
                </tfoot>
              </table>
            </div>
          </div>
        </>
      )}
    </section>
  );
});
