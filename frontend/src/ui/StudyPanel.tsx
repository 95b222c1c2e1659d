import { memo, useEffect, useMemo, useRef, useState } from "react";
import uPlot from "uplot";
import "uplot/dist/uPlot.min.css";
import { followStudy, studiesApi, type MeasureInfo, type MeasureKind, type StudyResult } from "../api/studies";
import { fileNameFor, resultKey, studyToCsv } from "../core/results";
import type { EditorStore } from "../core/store";
import {
  axesForRequest,
  axisProblem,
  axisValues,
  cell,
  cellEdges,
  defaultAxis,
  FINISHED,
  gridSize,
  IDLE_PROGRESS,
  looksLog,
  progressFraction,
  reduceProgress,
  runsThatRan,
  scaleColour,
  shortNumber,
  studyParameters,
  valueColour,
  valueRange,
  type AxisSpec,
  type StudyParameter,
  type StudyProgress,
} from "../core/study";
import { useEditorSelector } from "../hooks/useEditor";
import { studyInFlight } from "../core/stopping";
import { tick } from "./Plots";
import { StopButton } from "./StopButton";
import "./power-study.css";

function measureLabel(m: { kind: string; signal?: string | null; other?: string | null }): string {
  if (m.kind.endsWith("difference")) return `${m.kind}(${m.signal ?? "?"}, ${m.other ?? "?"})`;
  return m.kind.startsWith("energy") ? m.kind : `${m.kind}(${m.signal ?? "?"})`;
}

function NumberInput({ value, onChange, testid, title }: { value: number; onChange: (v: number) => void; testid: string; title?: string }) {
  const [text, setText] = useState(String(value));
  useEffect(() => setText(String(value)), [value]);
  return (
    <input
      type="number"
      step="any"
      data-testid={testid}
      title={title}
      value={text}
      onChange={(e) => {
        setText(e.target.value);
        const v = Number(e.target.value);
        if (e.target.value.trim() !== "" && Number.isFinite(v)) onChange(v);
      }}
    />
  );
}

function AxisEditor({ axis, index, params, onChange, onRemove }: { axis: AxisSpec; index: number; params: StudyParameter[]; onChange: (a: AxisSpec) => void; onRemove?: () => void }) {
  const p = params.find((q) => q.name === axis.parameter);
  return (
    <fieldset data-testid={`study-axis-${index}`}>
      <legend>{index === 0 ? "Parameter (x)" : "Second parameter (y)"}</legend>
      <select
        data-testid={`study-parameter-${index}`}
        value={axis.parameter}
        onChange={(e) => {
          const q = params.find((x) => x.name === e.target.value);
          if (q) onChange(defaultAxis(q, axis.count));
        }}
      >
        {params.map((q) => (
          <option key={q.name} value={q.name}>
            {q.name}
          </option>
        ))}
      </select>
      <label>
        from <NumberInput testid={`study-start-${index}`} value={axis.start} onChange={(v) => onChange({ ...axis, start: v })} />
      </label>
      <label>
        to <NumberInput testid={`study-stop-${index}`} value={axis.stop} onChange={(v) => onChange({ ...axis, stop: v })} />
      </label>
      {p?.unit && <span className="bs-unit">{p.unit}</span>}
      <label>
        points <NumberInput testid={`study-count-${index}`} value={axis.count} onChange={(v) => onChange({ ...axis, count: Math.round(v) })} />
      </label>
      <select data-testid={`study-spacing-${index}`} value={axis.spacing} onChange={(e) => onChange({ ...axis, spacing: e.target.value as AxisSpec["spacing"] })}>
        <option value="linear">linear</option>
        <option value="log">log</option>
      </select>
      {onRemove && (
        <button type="button" className="bs-link" data-testid={`study-remove-axis-${index}`} onClick={onRemove}>
          remove
        </button>
      )}
    </fieldset>
  );
}

/** A 1-axis study: the measure over the parameter, as a line with its points. */
function StudyLine({ result, unit }: { result: StudyResult; unit: string }) {
  const host = useRef<HTMLDivElement>(null);
  const axis = result.axes[0];
  useEffect(() => {
    const el = host.current;
    if (!el) return;
    const log = looksLog(axis.values);
    const opts: uPlot.Options = {
      width: Math.max(240, el.clientWidth),
      height: 220,
      legend: { show: true },
      scales: { x: { time: false, distr: log ? 3 : 1 } },
      axes: [
        { label: `${axis.parameter}${unit ? ` (${unit})` : ""}`, size: 42, font: "14px system-ui", labelFont: "bold 14px system-ui", values: (_u, s) => s.map(tick) },
        { size: 78, font: "14px system-ui", values: (_u, s) => s.map(tick) },
      ],
      series: [{ label: axis.parameter }, { label: measureLabel(result.measure), stroke: "#1f4e9c", width: 2, points: { show: true, size: 8 } }],
    };
    const u = new uPlot(opts, [axis.values, result.values], el);
    const ro = new ResizeObserver(() => el.clientWidth > 0 && u.setSize({ width: el.clientWidth, height: 220 }));
    ro.observe(el);
    return () => {
      ro.disconnect();
      u.destroy();
    };
  }, [result, unit, axis]);
  return <div ref={host} className="bs-chart-host" data-testid="study-line" data-points={axis.values.length} data-values={JSON.stringify(result.values)} />;
}

const MARGIN = { left: 78, right: 96, top: 12, bottom: 46 };

/** A 2-axis study as a heat map on a canvas: x the first parameter, y the second, a colour scale. */
function StudyHeatMap({ result, units }: { result: StudyResult; units: [string, string] }) {
  const host = useRef<HTMLDivElement>(null);
  const canvas = useRef<HTMLCanvasElement>(null);
  const [width, setWidth] = useState(640);
  const [tip, setTip] = useState<string>("");
  const height = 260;
  const [ax, ay] = result.axes;
  const range = useMemo(() => valueRange(result.values), [result]);
  const geometry = useMemo(() => {
    const lx = looksLog(ax.values);
    const ly = looksLog(ay.values);
    const ex = cellEdges(ax.values, lx);
    const ey = cellEdges(ay.values, ly);
    const f = (v: number, log: boolean) => (log ? Math.log10(v) : v);
    const plotW = Math.max(40, width - MARGIN.left - MARGIN.right);
    const plotH = height - MARGIN.top - MARGIN.bottom;
    const x = (v: number) => MARGIN.left + ((f(v, lx) - f(ex[0], lx)) / (f(ex[ex.length - 1], lx) - f(ex[0], lx))) * plotW;
    const y = (v: number) => MARGIN.top + plotH - ((f(v, ly) - f(ey[0], ly)) / (f(ey[ey.length - 1], ly) - f(ey[0], ly))) * plotH;
    return { ex, ey, x, y, plotW, plotH };
  }, [ax, ay, width]);

  useEffect(() => {
    const el = host.current;
    if (!el) return;
    const ro = new ResizeObserver(() => el.clientWidth > 0 && setWidth(el.clientWidth));
    ro.observe(el);
    setWidth(el.clientWidth || 640);
    return () => ro.disconnect();
  }, []);

  useEffect(() => {
    const c = canvas.current;
    if (!c) return;
    const dpr = window.devicePixelRatio || 1;
    c.width = Math.round(width * dpr);
    c.height = Math.round(height * dpr);
    c.style.width = `${width}px`;
    c.style.height = `${height}px`;
    const g = c.getContext("2d");
    if (!g) return;
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, width, height);
    g.fillStyle = "#fff";
    g.fillRect(0, 0, width, height);
    const { ex, ey, x, y, plotW, plotH } = geometry;
    for (let i = 0; i < ax.values.length; i++) {
      for (let j = 0; j < ay.values.length; j++) {
        g.fillStyle = valueColour(cell(result.values, result.shape, i, j), range);
        const x0 = x(ex[i]);
        const x1 = x(ex[i + 1]);
        const y0 = y(ey[j + 1]);
        const y1 = y(ey[j]);
        g.fillRect(x0, y0, x1 - x0 + 0.5, y1 - y0 + 0.5);
      }
    }
    g.strokeStyle = "#888";
    g.strokeRect(MARGIN.left, MARGIN.top, plotW, plotH);
    // Ticks at the grid's values (at most about 8 per axis).
    g.fillStyle = "#1b1f27";
    g.font = "13px system-ui";
    const every = (n: number) => Math.max(1, Math.ceil(n / 8));
    g.textAlign = "center";
    g.textBaseline = "top";
    ax.values.forEach((v, i) => {
      if (i % every(ax.values.length) !== 0 && i !== ax.values.length - 1) return;
      const px = x(v);
      g.fillRect(px - 0.5, MARGIN.top + plotH, 1, 4);
      g.fillText(shortNumber(v), px, MARGIN.top + plotH + 6);
    });
    g.textAlign = "right";
    g.textBaseline = "middle";
    ay.values.forEach((v, j) => {
      if (j % every(ay.values.length) !== 0 && j !== ay.values.length - 1) return;
      const py = y(v);
      g.fillRect(MARGIN.left - 4, py - 0.5, 4, 1);
      g.fillText(shortNumber(v), MARGIN.left - 6, py);
    });
    // Axis labels.
    g.font = "bold 14px system-ui";
    g.textAlign = "center";
    g.textBaseline = "bottom";
    g.fillText(`${ax.parameter}${units[0] ? ` (${units[0]})` : ""}`, MARGIN.left + plotW / 2, height - 2);
    g.save();
    g.translate(14, MARGIN.top + plotH / 2);
    g.rotate(-Math.PI / 2);
    g.textBaseline = "middle";
    g.fillText(`${ay.parameter}${units[1] ? ` (${units[1]})` : ""}`, 0, 0);
    g.restore();
    // The colour scale.
    const bx = width - MARGIN.right + 14;
    const bw = 16;
    for (let k = 0; k < plotH; k++) {
      const [r, gg, b] = scaleColour(1 - k / plotH);
      g.fillStyle = `rgb(${r}, ${gg}, ${b})`;
      g.fillRect(bx, MARGIN.top + k, bw, 1.5);
    }
    g.strokeStyle = "#888";
    g.strokeRect(bx, MARGIN.top, bw, plotH);
    g.fillStyle = "#1b1f27";
    g.font = "12px system-ui";
    g.textAlign = "left";
    g.textBaseline = "middle";
    if (range) {
      for (let k = 0; k <= 4; k++) {
        const v = range[0] + ((range[1] - range[0]) * k) / 4;
        g.fillText(shortNumber(v), bx + bw + 4, MARGIN.top + plotH - (plotH * k) / 4);
      }
    }
  }, [geometry, result, range, width, units, ax, ay]);

  const onMove = (e: React.MouseEvent<HTMLCanvasElement>) => {
    const r = (e.target as HTMLCanvasElement).getBoundingClientRect();
    const px = e.clientX - r.left;
    const py = e.clientY - r.top;
    const { ex, ey, x, y } = geometry;
    const i = ex.findIndex((_, k) => k < ex.length - 1 && px >= x(ex[k]) && px < x(ex[k + 1]));
    const j = ey.findIndex((_, k) => k < ey.length - 1 && py <= y(ey[k]) && py > y(ey[k + 1]));
    if (i < 0 || j < 0) return setTip("");
    setTip(`${ax.parameter} = ${shortNumber(ax.values[i], 4)}, ${ay.parameter} = ${shortNumber(ay.values[j], 4)}: ${shortNumber(cell(result.values, result.shape, i, j), 4)}`);
  };

  return (
    <div ref={host} className="bs-heatmap" data-testid="study-heatmap" data-shape={result.shape.join("x")}>
      <canvas ref={canvas} onMouseMove={onMove} onMouseLeave={() => setTip("")} />
      <div className="bs-heatmap-tip bs-muted" data-testid="study-heatmap-tip">
        {tip || `${measureLabel(result.measure)}: hover a cell for its value`}
      </div>
    </div>
  );
}

/**
 * The design aid: a parameter study of the open model. One or two of its parameters (those with
 * a range) over a grid, one measure of each run; the runs go to the server's process pool, the
 * progress comes back over a WebSocket, the result is a line (one parameter) or a heat map (two).
 */
export const StudyPanel = memo(function StudyPanel({ store }: { store: EditorStore }) {
  const { doc, seriesNames } = useEditorSelector(store, (s) => ({ doc: s.doc, seriesNames: s.seriesNames }));
  const params = useMemo(() => studyParameters(doc), [doc]);
  const names = useMemo(() => {
    const own = [...doc.observers.map((o) => o.name), ...Object.keys(doc.outputs)];
    return seriesNames.length ? seriesNames : own;
  }, [doc.observers, doc.outputs, seriesNames]);
  const [measures, setMeasures] = useState<MeasureInfo[]>([]);
  const [axes, setAxes] = useState<AxisSpec[]>([]);
  const [kind, setKind] = useState<MeasureKind>("peak");
  const [signal, setSignal] = useState("");
  const [other, setOther] = useState("");
  const [progress, setProgress] = useState<StudyProgress<StudyResult>>(IDLE_PROGRESS);
  const [startError, setStartError] = useState<string | null>(null);
  const stop = useRef<(() => void) | null>(null);
  const [ranFor, setRanFor] = useState<string | null>(null); // resultKey of the document the study ran on
  const key = resultKey(doc);
  const paramNames = params.map((p) => p.name).join(",");

  useEffect(() => {
    studiesApi.measures().then(setMeasures, (e) => setStartError(`cannot list the measures: ${(e as Error).message}`));
    return () => stop.current?.();
  }, []);
  // Another model (other parameters): a finished study's result is no longer about it.
  useEffect(() => {
    setProgress((p) => (FINISHED.has(p.status) ? IDLE_PROGRESS : p));
  }, [paramNames]);
  // Keep the axes on parameters the model has (a new model, a removed range).
  useEffect(() => {
    setAxes((cur) => {
      const kept = cur.filter((a) => params.some((p) => p.name === a.parameter));
      if (kept.length === 0 && params.length > 0) return [defaultAxis(params[0])];
      return kept.length === cur.length ? cur : kept;
    });
  }, [params]);
  useEffect(() => {
    if (names.length === 0) return;
    if (!names.includes(signal)) setSignal(names[0]);
    if (!names.includes(other)) setOther(names[Math.min(1, names.length - 1)]);
  }, [names]); // eslint-disable-line react-hooks/exhaustive-deps

  const info = measures.find((m) => m.kind === kind);
  const needs = info?.needs ?? ["signal"];
  const problems = axes.map(axisProblem).filter((p): p is string => p !== null);
  if (axes.length === 2 && axes[0].parameter === axes[1].parameter) problems.push("the two axes vary the same parameter: choose another for one of them");
  const size = gridSize(axes);
  const running = studyInFlight(progress.status);
  // The study in flight, for the Stop button beside Run (ui/Plots.tsx), which stops it too.
  const inFlight = running ? progress.id : null;
  useEffect(() => {
    if ((store.getState().studyInFlight ?? null) !== inFlight) store.set({ studyInFlight: inFlight });
  }, [store, inFlight]);
  useEffect(() => () => store.set({ studyInFlight: null }), [store]);
  const ran = runsThatRan(progress, progress.result);
  const fraction = progressFraction({ ...progress, done: ran });
  const unitOf = (name: string) => params.find((p) => p.name === name)?.unit ?? "";

  const run = async () => {
    stop.current?.();
    setStartError(null);
    setProgress({ ...IDLE_PROGRESS, status: "starting", total: size });
    const measure = { kind, ...(needs.includes("signal") ? { signal } : {}), ...(needs.includes("other") ? { other } : {}) };
    try {
      const model = store.getState().doc;
      setRanFor(resultKey(model));
      const started = await studiesApi.start({ model, axes: axesForRequest(axes), measure });
      let state: StudyProgress<StudyResult> = { ...IDLE_PROGRESS, id: started.id, status: started.status, done: started.done, total: started.total };
      setProgress(state);
      stop.current = followStudy(started, (m) => {
        state = reduceProgress(state, m);
        setProgress(state);
        if (FINISHED.has(state.status)) stop.current?.();
      });
    } catch (e) {
      setProgress(IDLE_PROGRESS);
      setStartError((e as Error).message);
    }
  };
  const cancel = () => {
    if (progress.id) void studiesApi.cancel(progress.id).catch((e) => setStartError((e as Error).message));
  };

  if (params.length === 0) {
    return (
      <section className="bs-study" data-testid="study-panel">
        <p className="bs-muted">A study varies the model's parameters that have a range (min and max). This model has none: give a parameter a min and max first.</p>
      </section>
    );
  }

  const result = progress.result;
  return (
    <section className="bs-study" data-testid="study-panel" data-status={progress.status}>
      <div className="bs-study-form">
        {axes.map((a, i) => (
          <AxisEditor
            key={i}
            axis={a}
            index={i}
            params={params}
            onChange={(b) => setAxes(axes.map((x, k) => (k === i ? b : x)))}
            onRemove={i === 1 ? () => setAxes(axes.slice(0, 1)) : undefined}
          />
        ))}
        {axes.length === 1 && params.length > 1 && (
          <button type="button" data-testid="study-add-axis" onClick={() => setAxes([...axes, defaultAxis(params.find((p) => p.name !== axes[0].parameter) ?? params[0])])}>
            + second parameter (heat map)
          </button>
        )}
        <fieldset data-testid="study-measure">
          <legend>Measure of each run</legend>
          <select data-testid="study-measure-kind" value={kind} onChange={(e) => setKind(e.target.value as MeasureKind)} title={info?.description}>
            {measures.map((m) => (
              <option key={m.kind} value={m.kind} title={m.description}>
                {m.kind}
              </option>
            ))}
          </select>
          {needs.includes("signal") && (
            <select data-testid="study-signal" value={signal} onChange={(e) => setSignal(e.target.value)}>
              {names.map((n) => (
                <option key={n} value={n}>
                  {n}
                </option>
              ))}
            </select>
          )}
          {needs.includes("other") && (
            <>
              <span>−</span>
              <select data-testid="study-other" value={other} onChange={(e) => setOther(e.target.value)}>
                {names.map((n) => (
                  <option key={n} value={n}>
                    {n}
                  </option>
                ))}
              </select>
            </>
          )}
          {info && <span className="bs-muted bs-measure-help">{info.description}</span>}
        </fieldset>
      </div>
      <div className="bs-plots-bar">
        <button type="button" className="bs-primary" data-testid="study-run" disabled={running || problems.length > 0 || size === 0} onClick={() => void run()}>
          ▶ Run study ({size} {size === 1 ? "run" : "runs"})
        </button>
        <StopButton testid="study-cancel" disabled={!running || !progress.id} onStop={cancel} title="Stop the study: keep the points that ran" />
        <div
          className="bs-progress"
          role="progressbar"
          aria-valuemin={0}
          aria-valuemax={progress.total}
          aria-valuenow={ran}
          data-testid="study-progress"
          data-done={ran}
          data-total={progress.total}
          data-status={progress.status}
        >
          <div className={`bs-progress-bar ${progress.status}`} style={{ width: `${(fraction * 100).toFixed(1)}%` }} />
          <span className="bs-progress-text">
            {progress.status === "idle" ? `${size} runs on the server's process pool` : `${progress.status}: ${ran} of ${progress.total} runs${progress.status === "cancelled" ? " ran" : ""}`}
          </span>
        </div>
      </div>
      {problems.map((p) => (
        <p key={p} className="bs-error" data-testid="study-problem">
          {p}
        </p>
      ))}
      {(startError || progress.error) && (
        <p className="bs-error" data-testid="study-error">
          {startError ?? progress.error}
        </p>
      )}
      {result && (
        <div className="bs-study-result" data-testid="study-result">
          <div className="bs-plot-head">
            <strong>{measureLabel(result.measure)}</strong>
            <span className="bs-muted">
              {" "}
              over {result.axes.map((a) => `${a.parameter} (${a.values.length})`).join(" × ")}
              {result.failures.length > 0 && ` · ${result.failures.length} runs failed (grey)`}
            </span>
            <button
              type="button"
              data-testid="study-export-csv"
              title="Download the study's values as CSV (one row per run)"
              onClick={() => {
                const csv = studyToCsv(result, measureLabel(result.measure));
                const a = document.createElement("a");
                a.href = "data:text/csv;charset=utf-8," + encodeURIComponent(csv);
                a.download = fileNameFor(`${doc.name}-study`, "csv");
                document.body.appendChild(a);
                a.click();
                a.remove();
              }}
            >
              CSV
            </button>
            {ranFor !== null && ranFor !== key && (
              <span className="bs-stale" data-testid="study-stale" title="The model changed since this study ran: run it again">
                out of date
              </span>
            )}
          </div>
          {result.axes.length === 1 ? (
            <StudyLine result={result} unit={unitOf(result.axes[0].parameter)} />
          ) : (
            <StudyHeatMap result={result} units={[unitOf(result.axes[0].parameter), unitOf(result.axes[1].parameter)]} />
          )}
        </div>
      )}
      {!result && axes.length > 0 && (
        <p className="bs-muted" data-testid="study-preview">
          {axes.map((a) => `${a.parameter}: ${axisValues(a).slice(0, 6).map((v) => shortNumber(v)).join(", ")}${a.count > 6 ? ", …" : ""}`).join(" · ")}
        </p>
      )}
    </section>
  );
});
