import { memo, useEffect, useMemo, useRef, useState } from "react";
import uPlot from "uplot";
import "uplot/dist/uPlot.min.css";
import { fitsApi, followFit } from "../api/fits";
import { datasetsOf } from "../core/datasets";
import { acceptFit, correlationColour, costPlotGeometry, fitParameterRows, fitProblems, fitRequest, IDLE_FIT, reduceFit, withStd, type FitForm, type FitMatchForm, type FitParameterForm, type FitProgress, type FitResult } from "../core/fit";
import { own } from "../core/keys";
import type { EditorStore } from "../core/store";
import { FINISHED } from "../core/study";
import { useEditorSelector } from "../hooks/useEditor";
import { saveToServer } from "./Documents";
import { tick } from "./Plots";
import { StopButton } from "./StopButton";
import "./fitting.css";

/** A number field that keeps what is typed until it is a number; blank is null where allowed. */
function NumberField({ value, onChange, testid, nullable = false, placeholder }: { value: number | null; onChange: (v: number | null) => void; testid: string; nullable?: boolean; placeholder?: string }) {
  const [text, setText] = useState(value === null ? "" : String(value));
  useEffect(() => setText(value === null ? "" : String(value)), [value]);
  return (
    <input
      type="number"
      step="any"
      data-testid={testid}
      placeholder={placeholder}
      value={text}
      onChange={(e) => {
        setText(e.target.value);
        const t = e.target.value.trim();
        if (t === "" && nullable) onChange(null);
        else if (t !== "" && Number.isFinite(Number(t))) onChange(Number(t));
      }}
    />
  );
}

/** The cost at each iteration on a log scale, as the fit reports it (SVG: its labels are text). */
function CostPlot({ costs }: { costs: [number, number][] }) {
  const [width, height] = [320, 150];
  const g = costPlotGeometry(costs, width, height);
  return (
    <svg className="bs-fit-cost" width={width} height={height} role="img" aria-label="The cost per iteration, log scale" data-testid="fit-cost-plot" data-points={costs.length} data-costs={JSON.stringify(costs.map((c) => c[1]))}>
      <rect x={52} y={8} width={width - 62} height={height - 34} fill="#fff" stroke="#c8ccd4" />
      {g.yTicks.map((t) => (
        <g key={t.label}>
          <line x1={52} x2={width - 10} y1={t.y} y2={t.y} stroke="#eceef2" />
          <text x={48} y={t.y + 4} textAnchor="end" fontSize={11}>
            {t.label}
          </text>
        </g>
      ))}
      {g.xTicks.map((t) => (
        <text key={t.label} x={t.x} y={height - 13} textAnchor="middle" fontSize={11}>
          {t.label}
        </text>
      ))}
      <text x={(width + 42) / 2} y={height - 1} textAnchor="middle" fontSize={11} fontWeight={600}>
        iteration
      </text>
      <text x={10} y={(height - 18) / 2} textAnchor="middle" fontSize={11} fontWeight={600} transform={`rotate(-90 10 ${(height - 18) / 2})`}>
        cost
      </text>
      <polyline points={g.points.map(([x, y]) => `${x.toFixed(1)},${y.toFixed(1)}`).join(" ")} fill="none" stroke="#d0021b" strokeWidth={2} />
      {g.points.map(([x, y], i) => (
        <circle key={i} cx={x} cy={y} r={3} fill="#d0021b" />
      ))}
    </svg>
  );
}

/** A matched column and the fitted series at the measured times: points and a line. */
function FitCurve({ result, match }: { result: FitResult; match: FitMatchForm }) {
  const host = useRef<HTMLDivElement>(null);
  const fitted = own(result.curves.series, match.series);
  const measured = own(result.curves.measured, match.column);
  useEffect(() => {
    const el = host.current;
    if (!el || !fitted || !measured) return;
    const u = new uPlot(
      {
        width: Math.max(260, el.clientWidth),
        height: 190,
        legend: { show: true },
        scales: { x: { time: false } },
        axes: [
          { label: "t (s)", size: 38, font: "12px system-ui", labelFont: "bold 12px system-ui" },
          { size: 64, font: "12px system-ui", values: (_u, s) => s.map(tick) },
        ],
        series: [
          { label: "t" },
          { label: `${match.column} (measured)`, stroke: "#c25e00", width: 0, paths: () => null, points: { show: true, size: 5, stroke: "#c25e00", fill: "#c25e00" } },
          { label: `${match.series} (fitted)`, stroke: "#1f4e9c", width: 2, points: { show: false } },
        ],
      },
      [result.curves.t, measured, fitted],
      el,
    );
    const ro = new ResizeObserver(() => el.clientWidth > 0 && u.setSize({ width: el.clientWidth, height: 190 }));
    ro.observe(el);
    return () => {
      ro.disconnect();
      u.destroy();
    };
  }, [result, match, fitted, measured]);
  if (!fitted || !measured) return null;
  return <div ref={host} className="bs-fit-curve" data-testid="fit-curve" data-series={match.series} data-column={match.column} data-points={result.curves.t.length} />;
}

/** The fitted values ± std, the correlations coloured by |r|, what the data cannot fix, the curves. */
function FitResultView({ result, names, matches, costs }: { result: FitResult; names: string[]; matches: FitMatchForm[]; costs: [number, number][] }) {
  return (
    <div className="bs-fit-result" data-testid="fit-result" data-success={result.success}>
      {costs.length > 0 && <CostPlot costs={costs} />}
      <table className="bs-fit-table" data-testid="fit-values">
        <thead>
          <tr>
            <th>parameter</th>
            <th>fitted ± std</th>
          </tr>
        </thead>
        <tbody>
          {names.map((n) => {
            const v = own(result.parameters, n);
            return (
              <tr key={n} data-testid="fit-value" data-parameter={n} data-value={v} data-std={own(result.std, n) ?? ""}>
                <th scope="row">{n}</th>
                <td className="num">{typeof v === "number" ? withStd(v, own(result.std, n)) : "–"}</td>
              </tr>
            );
          })}
        </tbody>
        <tfoot>
          <tr>
            <td colSpan={2} className="bs-muted">
              cost {tick(result.cost)} · {result.iterations} iterations, {result.evaluations} runs
            </td>
          </tr>
        </tfoot>
      </table>
      {names.length > 1 && (
        <table className="bs-fit-table" data-testid="fit-correlation" aria-label="Correlations of the fitted parameters">
          <thead>
            <tr>
              <th />
              {names.map((n) => (
                <th key={n}>{n}</th>
              ))}
            </tr>
          </thead>
          <tbody>
            {names.map((n, i) => (
              <tr key={n}>
                <th scope="row">{n}</th>
                {names.map((m, j) => {
                  const r = result.correlation[i]?.[j] ?? null;
                  return (
                    <td key={m} className="num" style={{ background: correlationColour(r) }} data-r={r ?? ""}>
                      {r === null ? "–" : r.toFixed(2)}
                    </td>
                  );
                })}
              </tr>
            ))}
          </tbody>
        </table>
      )}
      <div>
        <p className="bs-muted" data-testid="fit-message">
          {result.success ? "Converged" : "Stopped before converging"}: {result.message}
        </p>
        {result.identifiability.length > 0 ? (
          <ul className="bs-fit-notes" data-testid="fit-notes">
            {result.identifiability.map((note, i) => (
              <li key={i} data-kind={note.kind}>
                {note.message}
              </li>
            ))}
          </ul>
        ) : (
          <p className="bs-muted" data-testid="fit-notes-none">
            The data fix every fitted parameter.
          </p>
        )}
      </div>
      {matches.map((m, i) => (
        <FitCurve key={i} result={result} match={m} />
      ))}
    </div>
  );
}

/**
 * The Fit tab: choose parameters (bounds, start, log scale) so that result series match
 * measured columns of a data set (`POST /api/fits`). While it runs the cost falls live on a log
 * scale (the progress WebSocket); at the end the fitted values ± std, their correlations, what
 * the data cannot fix and the fitted curves over the data. Accept writes the values into the
 * parameters (one undoable edit) and saves a new revision as Save does; Discard leaves the model
 * as it was.
 */
export const FitPanel = memo(function FitPanel({ store }: { store: EditorStore }) {
  const { parameters, datasets, seriesNames } = useEditorSelector(store, (s) => ({ parameters: s.doc.parameters, datasets: s.doc.datasets, seriesNames: s.seriesNames }));
  const sets = useMemo(() => datasetsOf({ datasets }), [datasets]);
  const [form, setForm] = useState<FitForm>({ dataset: "", parameters: [], matches: [], t0: null, t1: null, maxEvaluations: 200 });
  const [progress, setProgress] = useState<FitProgress>(IDLE_FIT);
  const [startError, setStartError] = useState<string | null>(null);
  const [fitted, setFitted] = useState<{ names: string[]; matches: FitMatchForm[] } | null>(null);
  const stop = useRef<(() => void) | null>(null);
  useEffect(() => () => stop.current?.(), []);

  // Keep the rows on the model's parameters, what was typed in them kept.
  useEffect(() => {
    setForm((f) => {
      const typed = new Map(f.parameters.map((p) => [p.name, p]));
      return { ...f, parameters: fitParameterRows({ parameters }).map((p) => typed.get(p.name) ?? p) };
    });
  }, [parameters]);
  const columns = useMemo(() => Object.keys(sets.get(form.dataset)?.columns ?? {}), [sets, form.dataset]);
  // A data set of the model, and a first match: its first column against a series of that name, else the first.
  useEffect(() => {
    setForm((f) => {
      const dataset = sets.has(f.dataset) ? f.dataset : ([...sets.keys()][0] ?? "");
      const cols = Object.keys(sets.get(dataset)?.columns ?? {});
      const kept = f.matches.filter((m) => cols.includes(m.column));
      const matches = kept.length || !cols.length || !seriesNames.length ? kept : [{ series: seriesNames.includes(cols[0]) ? cols[0] : seriesNames[0], column: cols[0], weight: 1 }];
      return dataset === f.dataset && matches.length === f.matches.length ? f : { ...f, dataset, matches };
    });
  }, [sets, seriesNames]);

  const problems = fitProblems(form, columns, seriesNames);
  const running = progress.status === "starting" || progress.status === "queued" || progress.status === "running";
  const setParam = (i: number, p: Partial<FitParameterForm>) => setForm({ ...form, parameters: form.parameters.map((q, k) => (k === i ? { ...q, ...p } : q)) });
  const setMatch = (i: number, m: Partial<FitMatchForm>) => setForm({ ...form, matches: form.matches.map((q, k) => (k === i ? { ...q, ...m } : q)) });

  const start = async () => {
    stop.current?.();
    setStartError(null);
    setProgress({ ...IDLE_FIT, status: "starting" });
    setFitted({ names: form.parameters.filter((p) => p.on).map((p) => p.name), matches: form.matches });
    try {
      const started = await fitsApi.start(fitRequest(store.getState().doc, form));
      let state = reduceFit({ ...IDLE_FIT, id: started.id, status: "queued" }, { ...started, result: null });
      setProgress(state);
      stop.current = followFit(started, (m) => {
        state = reduceFit(state, m);
        setProgress(state);
        if (FINISHED.has(state.status)) stop.current?.();
      });
    } catch (e) {
      setProgress(IDLE_FIT);
      setStartError((e as Error).message);
    }
  };
  const cancel = () => {
    if (progress.id) void fitsApi.cancel(progress.id).catch((e) => setStartError((e as Error).message));
  };
  const accept = async () => {
    const result = progress.result;
    if (!result) return;
    if (!store.edit("Accept fitted parameters", (d) => acceptFit(d, result.parameters))) return;
    setProgress(IDLE_FIT);
    if (store.getState().saved) await saveToServer(store);
    else store.notify("The fitted values are in the model; it is not saved on the server yet: Save keeps it as a model with its first revision.");
  };

  if (sets.size === 0) {
    return (
      <section className="bs-fit" data-testid="fit-panel" data-status="idle">
        <p className="bs-muted">A fit matches the model's series to measured data: add a data set in the Data tab first.</p>
      </section>
    );
  }

  return (
    <section className="bs-fit" data-testid="fit-panel" data-status={progress.status}>
      <div className="bs-fit-form">
        <fieldset data-testid="fit-parameters">
          <legend>Parameters to fit</legend>
          <table className="bs-fit-params">
            <thead>
              <tr>
                <th />
                <th>min</th>
                <th>max</th>
                <th>start</th>
                <th>log</th>
              </tr>
            </thead>
            <tbody>
              {form.parameters.map((p, i) => (
                <tr key={p.name} data-testid="fit-parameter" data-parameter={p.name}>
                  <td>
                    <label>
                      <input type="checkbox" data-testid={`fit-on-${p.name}`} checked={p.on} onChange={(e) => setParam(i, { on: e.target.checked })} /> {p.name}
                      {p.unit && <span className="bs-muted"> [{p.unit}]</span>}
                    </label>
                  </td>
                  <td>
                    <NumberField testid={`fit-min-${p.name}`} value={p.min} onChange={(v) => v !== null && setParam(i, { min: v })} />
                  </td>
                  <td>
                    <NumberField testid={`fit-max-${p.name}`} value={p.max} onChange={(v) => v !== null && setParam(i, { max: v })} />
                  </td>
                  <td>
                    <NumberField testid={`fit-start-${p.name}`} value={p.start} onChange={(v) => v !== null && setParam(i, { start: v })} />
                  </td>
                  <td>
                    <input type="checkbox" data-testid={`fit-log-${p.name}`} checked={p.log} title="Search in log scale (min > 0)" onChange={(e) => setParam(i, { log: e.target.checked })} />
                  </td>
                </tr>
              ))}
            </tbody>
          </table>
        </fieldset>
        <fieldset data-testid="fit-matches">
          <legend>Match</legend>
          <label>
            data{" "}
            <select data-testid="fit-dataset" value={form.dataset} onChange={(e) => setForm({ ...form, dataset: e.target.value, matches: [] })}>
              {[...sets.keys()].map((n) => (
                <option key={n} value={n}>
                  {n}
                </option>
              ))}
            </select>
          </label>
          {form.matches.map((m, i) => (
            <span key={i} className="bs-fit-match" data-testid={`fit-match-${i}`}>
              <select data-testid={`fit-series-${i}`} value={m.series} title="The simulated series" onChange={(e) => setMatch(i, { series: e.target.value })}>
                {seriesNames.map((n) => (
                  <option key={n} value={n}>
                    {n}
                  </option>
                ))}
              </select>
              {" → "}
              <select data-testid={`fit-column-${i}`} value={m.column} title="The measured column" onChange={(e) => setMatch(i, { column: e.target.value })}>
                {columns.map((c) => (
                  <option key={c} value={c}>
                    {form.dataset}.{c}
                  </option>
                ))}
              </select>
              <label title="Weight of its residuals (say 1 / the column's noise, to mix units)">
                {" "}weight <NumberField testid={`fit-weight-${i}`} value={m.weight} onChange={(v) => v !== null && setMatch(i, { weight: v })} />
              </label>
              <button type="button" className="bs-link" data-testid={`fit-match-remove-${i}`} onClick={() => setForm({ ...form, matches: form.matches.filter((_, k) => k !== i) })}>
                remove
              </button>
            </span>
          ))}
          <button
            type="button"
            data-testid="fit-add-match"
            disabled={!columns.length || !seriesNames.length}
            onClick={() => setForm({ ...form, matches: [...form.matches, { series: seriesNames[0], column: columns[0], weight: 1 }] })}
          >
            + match
          </button>
        </fieldset>
        <fieldset data-testid="fit-window">
          <legend>Window (blank: all the data)</legend>
          <label>
            from <NumberField testid="fit-t0" nullable value={form.t0} placeholder="first" onChange={(v) => setForm({ ...form, t0: v })} /> s
          </label>
          <label>
            to <NumberField testid="fit-t1" nullable value={form.t1} placeholder="last" onChange={(v) => setForm({ ...form, t1: v })} /> s
          </label>
          <label title="Runs of the model the fit may take, Jacobians included">
            runs ≤ <NumberField testid="fit-evaluations" value={form.maxEvaluations} onChange={(v) => v !== null && setForm({ ...form, maxEvaluations: v })} />
          </label>
        </fieldset>
      </div>
      <div className="bs-plots-bar">
        <button type="button" className="bs-primary" data-testid="fit-start" disabled={running || problems.length > 0} onClick={() => void start()}>
          ▶ Fit
        </button>
        <StopButton testid="fit-stop" disabled={!running || !progress.id} onStop={cancel} title="Stop the fit: keep the best values it found" />
        <span className="bs-muted" data-testid="fit-status" data-iteration={progress.iteration} data-evaluations={progress.evaluations}>
          {progress.status === "idle" ? "" : `${progress.status}: iteration ${progress.iteration}, ${progress.evaluations} runs${progress.costs.length ? `, cost ${tick(progress.costs[progress.costs.length - 1][1])}` : ""}`}
        </span>
      </div>
      {problems.map((p) => (
        <p key={p} className="bs-error" data-testid="fit-problem">
          {p}
        </p>
      ))}
      {(startError || progress.error) && (
        <p className="bs-error" data-testid="fit-error">
          {startError ?? progress.error}
        </p>
      )}
      {progress.status === "cancelled" && progress.best && (
        <p className="bs-muted" data-testid="fit-best">
          Stopped; best so far: {Object.entries(progress.best).map(([k, v]) => `${k} = ${Number(v.toPrecision(6))}`).join(", ")}
        </p>
      )}
      {!progress.result && progress.status !== "idle" && progress.costs.length > 0 && (
        <div className="bs-fit-running">
          <CostPlot costs={progress.costs} />
        </div>
      )}
      {progress.result && fitted && (
        <>
          <FitResultView result={progress.result} names={fitted.names} matches={fitted.matches} costs={progress.costs} />
          <div className="bs-fit-actions">
            <button type="button" className="bs-primary" data-testid="fit-accept" title="Write the fitted values into the parameters (undoable) and save a new revision" onClick={() => void accept()}>
              Accept
            </button>
            <button type="button" data-testid="fit-discard" title="Leave the model as it is" onClick={() => setProgress(IDLE_FIT)}>
              Discard
            </button>
            <span className="bs-muted">Accept writes {fitted.names.join(", ")} into the model{store.getState().saved ? " and saves a new revision" : " (not saved on the server yet: Save after)"}.</span>
          </div>
        </>
      )}
    </section>
  );
});
