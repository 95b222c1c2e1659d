import { memo, useEffect, useMemo, useRef, useState } from "react";
import uPlot from "uplot";
import "uplot/dist/uPlot.min.css";
import { api } from "../api/client";
import { followMonteCarlo, montecarloApi, sensitivityApi, type MonteCarloResult, type SensitivityResponse } from "../api/sensitivity";
import type { ModelDocument } from "../core/document";
import { resultKey } from "../core/results";
import {
  bandSeries,
  DEFAULT_SAMPLES,
  DEFAULT_STEP,
  defaultDistribution,
  defaultOutput,
  failureSummary,
  keepChosen,
  MAX_SENSITIVITY_PARAMETERS,
  monteCarloProblems,
  monteCarloRequest,
  numericParameters,
  outputChoices,
  rankingRows,
  sensitivityCurves,
  sensitivityProblems,
  sensitivityRequest,
  stdOf,
  toggled,
  type DistributionForm,
  type NumericParameter,
  type RankingRow,
} from "../core/sensitivity";
import { newRunId } from "../core/stopping";
import type { EditorStore } from "../core/store";
import { FINISHED, IDLE_PROGRESS, progressFraction, reduceProgress, shortNumber, type StudyProgress } from "../core/study";
import { useEditorSelector } from "../hooks/useEditor";
import { tick } from "./Plots";
import { StopButton } from "./StopButton";
import "./power-study.css";
import "./sensitivity.css";

/** A number field that keeps what is typed and reports only numbers. */
function NumberInput({ value, onChange, testid, title, width }: { value: number; onChange: (v: number) => void; testid: string; title?: string; width?: number }) {
  const [text, setText] = useState(String(value));
  useEffect(() => setText(String(value)), [value]);
  return (
    <input
      type="number"
      step="any"
      data-testid={testid}
      title={title}
      value={text}
      style={width ? { width } : undefined}
      onChange={(e) => {
        setText(e.target.value);
        const v = Number(e.target.value);
        if (e.target.value.trim() !== "" && Number.isFinite(v)) onChange(v);
      }}
    />
  );
}

/** The chosen outputs as chips (each removable) and a select adding another; names are React text. */
function OutputPicker({ testid, chosen, offered, onChange }: { testid: string; chosen: string[]; offered: string[]; onChange: (names: string[]) => void }) {
  const rest = offered.filter((n) => !chosen.includes(n));
  return (
    <fieldset data-testid={testid}>
      <legend>Outputs</legend>
      {chosen.map((n) => (
        <span key={n} className="bs-chip" data-testid={`${testid}-chip`} data-name={n}>
          {n}
          <button type="button" className="bs-link" aria-label={`remove ${n}`} title="Remove this output" onClick={() => onChange(toggled(chosen, n, false))}>
            ×
          </button>
        </span>
      ))}
      <select data-testid={`${testid}-add`} value="" onChange={(e) => e.target.value && onChange(toggled(chosen, e.target.value, true))} disabled={rest.length === 0}>
        <option value="">{chosen.length ? "+ output" : "choose an output"}</option>
        {rest.map((n) => (
          <option key={n} value={n}>
            {n}
          </option>
        ))}
      </select>
    </fieldset>
  );
}

const FONT = "13px system-ui";

/** The normalised sensitivities of one output over time: one curve per parameter, gaps where not given, one highlighted. */
function SensitivityChart({ answer, output, highlighted }: { answer: SensitivityResponse; output: string; highlighted: string | null }) {
  const host = useRef<HTMLDivElement>(null);
  const curves = useMemo(() => sensitivityCurves(answer, output), [answer, output]);
  useEffect(() => {
    const el = host.current;
    if (!el) return;
    const opts: uPlot.Options = {
      width: Math.max(240, el.clientWidth),
      height: 190,
      legend: { show: true },
      cursor: { drag: { x: true, y: false } },
      scales: { x: { time: false } },
      axes: [
        { label: "t (s)", size: 38, font: FONT, labelFont: `bold ${FONT}`, values: (_u, s) => s.map(tick) },
        { label: "(p / y) dy/dp", labelSize: 20, labelFont: `bold ${FONT}`, size: 62, font: FONT, values: (_u, s) => s.map(tick) },
      ],
      series: [
        { label: "t" },
        ...curves.labels.map((p, i) => ({
          label: p,
          stroke: highlighted === null || highlighted === p ? curves.colours[i] : `${curves.colours[i]}40`,
          width: highlighted === p ? 3.5 : 1.75,
          value: (_u: uPlot, v: number | null) => shortNumber(v, 4),
        })),
      ],
    };
    const u = new uPlot(opts, curves.data as uPlot.AlignedData, el);
    const ro = new ResizeObserver(() => el.clientWidth > 0 && u.setSize({ width: el.clientWidth, height: 190 }));
    ro.observe(el);
    return () => {
      ro.disconnect();
      u.destroy();
    };
  }, [curves, output, highlighted]);
  return <div ref={host} className="bs-chart-host" data-testid="sens-chart" data-output={output} data-curves={curves.labels.length} data-highlighted={highlighted ?? ""} />;
}

/** The ranking of one output's parameters: score as a bar, the peak |S| and when; a row highlights its curve. */
function RankingTable({ rows, highlighted, onChoose }: { rows: RankingRow[]; highlighted: string | null; onChoose: (p: string) => void }) {
  return (
    <div className="bs-sens-table-host">
      <table className="bs-sens-table" data-testid="sens-ranking">
        <thead>
          <tr>
            <th>#</th>
            <th>parameter</th>
            <th title="RMS over the run of p dy/dp / max|y|: the share of the output's scale a 100 % change of the parameter moves">score</th>
            <th title="The largest |(p / y) dy/dp|, where it is given">peak |S|</th>
            <th title="When the peak occurs">at t (s)</th>
          </tr>
        </thead>
        <tbody>
          {rows.map((r) => (
            <tr
              key={r.parameter}
              data-testid="sens-row"
              data-parameter={r.parameter}
              data-score={r.score}
              data-rank={r.rank}
              className={highlighted === r.parameter ? "chosen" : ""}
              aria-selected={highlighted === r.parameter}
              tabIndex={0}
              title="Highlight its curve"
              onClick={() => onChoose(r.parameter)}
              onKeyDown={(e) => (e.key === "Enter" || e.key === " ") && (e.preventDefault(), onChoose(r.parameter))}
            >
              <td className="num">{r.rank}</td>
              <td>
                <span className="bs-swatch" style={{ background: r.colour }} />
                {r.parameter}
              </td>
              <td className="bs-sens-score">
                <span className="bs-sens-bar" style={{ width: `${(r.share * 100).toFixed(1)}%`, background: r.colour }} />
                <span className="num">{shortNumber(r.score)}</span>
              </td>
              <td className="num">{shortNumber(r.peak)}</td>
              <td className="num">{shortNumber(r.peakT)}</td>
            </tr>
          ))}
        </tbody>
      </table>
    </div>
  );
}

function OutputSensitivity({ answer, output }: { answer: SensitivityResponse; output: string }) {
  const [highlighted, setHighlighted] = useState<string | null>(null);
  const rows = useMemo(() => rankingRows(answer, output), [answer, output]);
  return (
    <div className="bs-sens-output" data-testid="sens-output" data-output={output}>
      <div className="bs-plot-head">
        <strong>Sensitivity of {output}</strong>
        <span className="bs-muted">normalised, y = {output}; gaps where |y| is too small to divide by; click a parameter to highlight its curve</span>
      </div>
      <div className="bs-sens-body">
        <SensitivityChart answer={answer} output={output} highlighted={highlighted} />
        <RankingTable rows={rows} highlighted={highlighted} onChoose={(p) => setHighlighted((h) => (h === p ? null : p))} />
      </div>
    </div>
  );
}

type RunStatus = "idle" | "running" | "ok" | "error" | "stopped";

/** Sensitivities of the chosen outputs to the chosen parameters (`POST /api/sensitivity`), with Stop. */
function SensitivitySection({ store, doc, params, offered }: { store: EditorStore; doc: ModelDocument; params: NumericParameter[]; offered: string[] }) {
  const [outputs, setOutputs] = useState<string[] | null>(null); // null: the default output
  const [vary, setVary] = useState<string[] | null>(null); // null: every numeric parameter
  const [step, setStep] = useState(DEFAULT_STEP);
  const [answer, setAnswer] = useState<SensitivityResponse | null>(null);
  const [status, setStatus] = useState<RunStatus>("idle");
  const [error, setError] = useState<string | null>(null);
  const [ranFor, setRanFor] = useState<string | null>(null);
  const running = useRef<{ run: string; ctl: AbortController } | null>(null);
  useEffect(() => () => running.current?.ctl.abort(), []);

  const fallback = defaultOutput(doc, offered);
  const chosenOutputs = outputs === null ? (fallback ? [fallback] : []) : keepChosen(outputs, offered);
  const names = params.map((p) => p.name);
  const chosenVary = vary === null ? names.slice(0, MAX_SENSITIVITY_PARAMETERS) : keepChosen(vary, names);
  const form = { outputs: chosenOutputs, vary: chosenVary, step };
  const problems = sensitivityProblems(form);

  const run = async () => {
    running.current?.ctl.abort();
    const model = store.getState().doc;
    const id = newRunId();
    const ctl = new AbortController();
    running.current = { run: id, ctl };
    setStatus("running");
    setError(null);
    try {
      const a = await sensitivityApi.run(sensitivityRequest(model, form, id), ctl.signal);
      if (running.current?.ctl !== ctl) return;
      setAnswer(a);
      setRanFor(resultKey(model));
      setStatus("ok");
    } catch (e) {
      if (running.current?.ctl !== ctl || ctl.signal.aborted) return;
      const stopped = (e as { problems?: { code?: string }[] }).problems?.some((p) => p.code === "stopped");
      setStatus(stopped ? "stopped" : "error");
      setError(stopped ? "Stopped: sensitivities have no partial answer." : (e as Error).message);
    } finally {
      if (running.current?.ctl === ctl) running.current = null;
    }
  };
  const stop = () => {
    const r = running.current;
    if (r) void api.stopRun(r.run).catch(() => undefined);
  };
  const busy = status === "running";
  const runs = 1 + 2 * chosenVary.length;
  const key = resultKey(doc);

  return (
    <section className="bs-sens-section" data-testid="sens-section" data-status={status}>
      <h3>Sensitivity</h3>
      <div className="bs-study-form">
        <OutputPicker testid="sens-outputs" chosen={chosenOutputs} offered={offered} onChange={setOutputs} />
        <fieldset data-testid="sens-parameters" className="bs-sens-parameters">
          <legend>
            Parameters ({chosenVary.length} of {names.length}){" "}
            <button type="button" className="bs-link" data-testid="sens-all" onClick={() => setVary(names.slice(0, MAX_SENSITIVITY_PARAMETERS))}>
              all
            </button>{" "}
            <button type="button" className="bs-link" data-testid="sens-none" onClick={() => setVary([])}>
              none
            </button>
          </legend>
          {params.map((p) => (
            <label key={p.name} className="bs-sens-check" title={`${p.name} = ${shortNumber(p.value, 4)}${p.unit ? ` ${p.unit}` : ""}`}>
              <input type="checkbox" data-testid="sens-parameter" data-name={p.name} checked={chosenVary.includes(p.name)} onChange={(e) => setVary(toggled(chosenVary, p.name, e.target.checked))} />
              {p.name}
            </label>
          ))}
          {params.length === 0 && <span className="bs-muted">The model has no parameter given as a number.</span>}
        </fieldset>
        <fieldset>
          <legend>Relative step</legend>
          <NumberInput testid="sens-step" value={step} onChange={setStep} title="Each parameter is moved to p (1 ± step) for the central differences" width={80} />
        </fieldset>
      </div>
      <div className="bs-plots-bar">
        <button type="button" className="bs-primary" data-testid="sens-run" disabled={busy || problems.length > 0} onClick={() => void run()}>
          ▶ Run sensitivities ({runs} runs)
        </button>
        <StopButton testid="sens-stop" disabled={!busy} onStop={stop} title="Stop the sensitivity runs" />
        <span className="bs-muted" data-testid="sens-status">
          {busy ? `Running ${runs} simulations…` : status === "ok" && answer ? `${answer.runs} runs, ${answer.parameters.length} parameters` : ""}
        </span>
        {answer && ranFor !== null && ranFor !== key && (
          <span className="bs-stale" data-testid="sens-stale" title="The model changed since these sensitivities ran: run them again">
            out of date
          </span>
        )}
      </div>
      {problems.map((p) => (
        <p key={p} className="bs-error" data-testid="sens-problem">
          {p}
        </p>
      ))}
      {error && (
        <p className={status === "stopped" ? "bs-muted" : "bs-error"} data-testid="sens-error">
          {error}
        </p>
      )}
      {answer && answer.notes.length > 0 && (
        <ul className="bs-frequency-notes" data-testid="sens-notes">
          {answer.notes.map((n, i) => (
            <li key={i}>{n.message}</li>
          ))}
        </ul>
      )}
      {answer && answer.outputs.map((o) => <OutputSensitivity key={`${o}|${answer.t.length}|${answer.runs}`} answer={answer} output={o} />)}
    </section>
  );
}

/** The band of one output: the 5-95 % band filled lightly, the mean, the nominal run. */
function BandChart({ result, output, nominal }: { result: MonteCarloResult; output: string; nominal: { t: number[]; y: (number | null)[] } | null }) {
  const host = useRef<HTMLDivElement>(null);
  const [drawn, setDrawn] = useState(false);
  const band = useMemo(() => bandSeries(result, output, nominal), [result, output, nominal]);
  useEffect(() => {
    const el = host.current;
    if (!el) return;
    const value = (_u: uPlot, v: number | null) => shortNumber(v, 4);
    const opts: uPlot.Options = {
      width: Math.max(240, el.clientWidth),
      height: 200,
      legend: { show: true },
      cursor: { drag: { x: true, y: false } },
      scales: { x: { time: false } },
      axes: [
        { label: "t (s)", size: 38, font: FONT, labelFont: `bold ${FONT}`, values: (_u, s) => s.map(tick) },
        { label: output, labelSize: 20, labelFont: `bold ${FONT}`, size: 62, font: FONT, values: (_u, s) => s.map(tick) },
      ],
      series: [
        { label: "t" },
        { label: "5–95 % band (95 %)", stroke: "rgba(31, 78, 156, 0.35)", width: 1, value },
        { label: "5 %", stroke: "rgba(31, 78, 156, 0.35)", width: 1, value },
        { label: "mean", stroke: "#1f4e9c", width: 2, value },
        ...(band.hasNominal ? [{ label: "nominal", stroke: "#d0021b", width: 1.5, dash: [6, 4], value }] : []),
      ],
      bands: [{ series: [1, 2], fill: "rgba(31, 78, 156, 0.14)" }],
      hooks: {
        // The band is drawn when uPlot has built the clip of its fill on the lower edge (the 5 % series).
        draw: [(u: uPlot) => setDrawn(!!(u.series[2] as uPlot.Series & { _paths?: { band?: unknown } })._paths?.band)],
      },
    };
    const u = new uPlot(opts, band.data as uPlot.AlignedData, el);
    const ro = new ResizeObserver(() => el.clientWidth > 0 && u.setSize({ width: el.clientWidth, height: 200 }));
    ro.observe(el);
    return () => {
      ro.disconnect();
      u.destroy();
    };
  }, [band, output]);
  return <div ref={host} className="bs-chart-host" data-testid="mc-chart" data-output={output} data-band-drawn={drawn ? "1" : "0"} data-nominal={band.hasNominal ? "1" : "0"} />;
}

/** One parameter's distribution: normal (± per cent of its value, or a std) or uniform (min, max). */
function DistributionEditor({ d, p, index, onChange, onRemove }: { d: DistributionForm; p: NumericParameter | undefined; index: number; onChange: (d: DistributionForm) => void; onRemove: () => void }) {
  const unit = p?.unit ? ` ${p.unit}` : "";
  return (
    <div className="bs-mc-dist" data-testid="mc-distribution" data-parameter={d.parameter}>
      <strong>{d.parameter}</strong>
      <span className="bs-muted">
        {" "}= {shortNumber(p?.value, 4)}
        {unit}
      </span>
      <select data-testid={`mc-kind-${index}`} value={d.kind} onChange={(e) => onChange({ ...d, kind: e.target.value === "uniform" ? "uniform" : "normal" })}>
        <option value="normal">normal</option>
        <option value="uniform">uniform</option>
      </select>
      {d.kind === "normal" ? (
        <>
          <select data-testid={`mc-spread-${index}`} value={d.spread} onChange={(e) => onChange({ ...d, spread: e.target.value === "std" ? "std" : "percent" })}>
            <option value="percent">± %</option>
            <option value="std">std</option>
          </select>
          {d.spread === "percent" ? (
            <label title="The standard deviation as a per cent of the parameter's value">
              σ = <NumberInput testid={`mc-percent-${index}`} value={d.percent} onChange={(v) => onChange({ ...d, percent: v })} width={64} /> %
              <span className="bs-muted"> ({shortNumber(p ? stdOf(d, p.value) : null)}{unit})</span>
            </label>
          ) : (
            <label>
              σ = <NumberInput testid={`mc-std-${index}`} value={d.std} onChange={(v) => onChange({ ...d, std: v })} width={86} />
              {unit}
            </label>
          )}
        </>
      ) : (
        <>
          <label>
            min <NumberInput testid={`mc-min-${index}`} value={d.min} onChange={(v) => onChange({ ...d, min: v })} width={86} />
          </label>
          <label>
            max <NumberInput testid={`mc-max-${index}`} value={d.max} onChange={(v) => onChange({ ...d, max: v })} width={86} />
          </label>
        </>
      )}
      <button type="button" className="bs-link" data-testid={`mc-remove-${index}`} aria-label={`remove the distribution of ${d.parameter}`} onClick={onRemove}>
        remove
      </button>
    </div>
  );
}

/** A Monte Carlo study (`/api/montecarlo`): the parameters drawn, the band of the outputs, progress over its WebSocket. */
function MonteCarloSection({ store, doc, params, offered }: { store: EditorStore; doc: ModelDocument; params: NumericParameter[]; offered: string[] }) {
  const [dists, setDists] = useState<DistributionForm[]>([]);
  const [outputs, setOutputs] = useState<string[] | null>(null);
  const [samples, setSamples] = useState(DEFAULT_SAMPLES);
  const [seed, setSeed] = useState(0);
  const [progress, setProgress] = useState<StudyProgress<MonteCarloResult>>(IDLE_PROGRESS);
  const [startError, setStartError] = useState<string | null>(null);
  const [nominal, setNominal] = useState<Map<string, { t: number[]; y: (number | null)[] }>>(new Map());
  const [ranFor, setRanFor] = useState<string | null>(null);
  const follow = useRef<(() => void) | null>(null);
  useEffect(() => () => follow.current?.(), []);

  const byName = useMemo(() => new Map(params.map((p) => [p.name, p])), [params]);
  const kept = dists.filter((d) => byName.has(d.parameter));
  const fallback = defaultOutput(doc, offered);
  const chosenOutputs = outputs === null ? (fallback ? [fallback] : []) : keepChosen(outputs, offered);
  const form = { distributions: kept, outputs: chosenOutputs, samples, seed };
  const problems = monteCarloProblems(form, params);
  const running = progress.status === "starting" || progress.status === "queued" || progress.status === "running";
  const fraction = progressFraction(progress);
  const free = params.filter((p) => !kept.some((d) => d.parameter === p.name));
  const key = resultKey(doc);

  const start = async () => {
    follow.current?.();
    setStartError(null);
    setProgress({ ...IDLE_PROGRESS, status: "starting", total: samples });
    const model = store.getState().doc;
    setRanFor(resultKey(model));
    // The nominal run, on the same document and settings: a distinct line over the band.
    setNominal(new Map());
    sensitivityApi.nominal(model, form.outputs).then(
      (a) => setNominal(new Map(form.outputs.flatMap((o) => (o in a.series ? [[o, { t: a.t, y: new Map(Object.entries(a.series)).get(o) ?? [] }] as const] : [])))),
      () => undefined, // the band is drawn without it
    );
    try {
      const started = await montecarloApi.start(monteCarloRequest(model, form, params));
      let state: StudyProgress<MonteCarloResult> = { ...IDLE_PROGRESS, id: started.id, status: started.status, done: started.done, total: started.total };
      setProgress(state);
      follow.current = followMonteCarlo(started, (m) => {
        state = reduceProgress(state, m);
        setProgress(state);
        if (FINISHED.has(state.status)) follow.current?.();
      });
    } catch (e) {
      setProgress(IDLE_PROGRESS);
      setStartError((e as Error).message);
    }
  };
  const cancel = () => {
    if (progress.id) void montecarloApi.cancel(progress.id).catch((e) => setStartError((e as Error).message));
  };
  const result = progress.result;
  const failures = result ? failureSummary(result.failures) : [];

  return (
    <section className="bs-sens-section" data-testid="mc-section" data-status={progress.status}>
      <h3>Monte Carlo</h3>
      <div className="bs-study-form">
        <fieldset data-testid="mc-distributions" className="bs-mc-dists">
          <legend>Parameters drawn</legend>
          {kept.map((d, i) => (
            <DistributionEditor key={d.parameter} d={d} p={byName.get(d.parameter)} index={i} onChange={(n) => setDists(kept.map((x, k) => (k === i ? n : x)))} onRemove={() => setDists(kept.filter((_, k) => k !== i))} />
          ))}
          <select
            data-testid="mc-add"
            value=""
            disabled={free.length === 0}
            onChange={(e) => {
              const p = byName.get(e.target.value);
              if (p) setDists([...kept, defaultDistribution(p)]);
            }}
          >
            <option value="">+ parameter</option>
            {free.map((p) => (
              <option key={p.name} value={p.name}>
                {p.name}
              </option>
            ))}
          </select>
        </fieldset>
        <OutputPicker testid="mc-outputs" chosen={chosenOutputs} offered={offered} onChange={setOutputs} />
        <fieldset>
          <legend>Runs</legend>
          <label>
            samples <NumberInput testid="mc-samples" value={samples} onChange={(v) => setSamples(Math.round(v))} width={70} />
          </label>
          <label title="The same seed draws the same samples">
            seed <NumberInput testid="mc-seed" value={seed} onChange={(v) => setSeed(Math.round(v))} width={70} />
          </label>
        </fieldset>
      </div>
      <div className="bs-plots-bar">
        <button type="button" className="bs-primary" data-testid="mc-start" disabled={running || problems.length > 0} onClick={() => void start()}>
          ▶ Start Monte Carlo ({samples} runs)
        </button>
        <StopButton testid="mc-cancel" disabled={!running || !progress.id} onStop={cancel} title="Cancel the Monte Carlo study: the band of the runs that ran" />
        <div
          className="bs-progress"
          role="progressbar"
          aria-valuemin={0}
          aria-valuemax={progress.total}
          aria-valuenow={progress.done}
          data-testid="mc-progress"
          data-done={progress.done}
          data-total={progress.total}
          data-status={progress.status}
        >
          <div className={`bs-progress-bar ${progress.status}`} style={{ width: `${(fraction * 100).toFixed(1)}%` }} />
          <span className="bs-progress-text">{progress.status === "idle" ? `${samples} runs on the server's process pool` : `${progress.status}: ${progress.done} of ${progress.total} runs`}</span>
        </div>
        {result && ranFor !== null && ranFor !== key && (
          <span className="bs-stale" data-testid="mc-stale" title="The model changed since this band ran: start it again">
            out of date
          </span>
        )}
      </div>
      {problems.map((p) => (
        <p key={p} className="bs-error" data-testid="mc-problem">
          {p}
        </p>
      ))}
      {(startError || progress.error) && (
        <p className="bs-error" data-testid="mc-error">
          {startError ?? progress.error}
        </p>
      )}
      {result && (
        <div data-testid="mc-result" data-runs={result.runs} data-failures={result.failures.length}>
          <p className="bs-muted" data-testid="mc-summary">
            {result.runs} runs in the band{result.failures.length > 0 ? `, ${result.failures.length} failed:` : ", none failed"}
          </p>
          {failures.length > 0 && (
            <ul className="bs-mc-failures" data-testid="mc-failures">
              {failures.map((f) => (
                <li key={f.message} data-count={f.count}>
                  {f.count} × {f.message}
                </li>
              ))}
            </ul>
          )}
          {Object.keys(result.quantiles).map((o) => (
            <div key={o} className="bs-sens-output" data-testid="mc-output" data-output={o}>
              <div className="bs-plot-head">
                <strong>{o}</strong>
                <span className="bs-muted">mean and 5–95 % band of {result.runs} runs; the nominal run dashed</span>
              </div>
              <BandChart result={result} output={o} nominal={nominal.get(o) ?? null} />
            </div>
          ))}
        </div>
      )}
    </section>
  );
}

/**
 * The Sensitivity tab (issue #16): which parameter moves which output, and when (normalised
 * sensitivities over time, ranked), and the band the outputs fall in when the parameters are
 * drawn from distributions (Monte Carlo on the study machinery). Both run on the document as it
 * is, its sliders' values included. Names are user text: React text nodes and uPlot labels
 * (which uPlot sets as text), lookups through Maps.
 */
export const SensitivityPanel = memo(function SensitivityPanel({ store }: { store: EditorStore }) {
  const { doc, seriesNames } = useEditorSelector(store, (s) => ({ doc: s.doc, seriesNames: s.seriesNames }));
  const params = useMemo(() => numericParameters(doc), [doc]);
  const offered = useMemo(() => outputChoices(doc, seriesNames), [doc, seriesNames]);
  return (
    <section className="bs-study bs-sens" data-testid="sensitivity-panel">
      <SensitivitySection store={store} doc={doc} params={params} offered={offered} />
      <MonteCarloSection store={store} doc={doc} params={params} offered={offered} />
    </section>
  );
});
