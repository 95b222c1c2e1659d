import { memo, useEffect, useMemo, useRef, useState } from "react";
import { createPortal } from "react-dom";
import uPlot from "uplot";
import "uplot/dist/uPlot.min.css";
import { setPlots } from "../core/commands";
import { emptyDocument, type Plot } from "../core/document";
import { resultToCsv, defaultPlots, fileNameFor, resultKey, seriesOf, seriesGroups } from "../core/results";
import { own } from "../core/keys";
import { axisLabel, describeSeries, legendValue, seriesTitle, type SeriesInfo } from "../core/signals";
import { xyPlotSvg } from "../core/xyPlot";
import "./exports.css";
import type { Diagnostic, SimulationResult } from "../api/wire";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";
import { canStop, runStatusText } from "../core/stopping";
import { StopButton } from "./StopButton";
import { EventMarks, type PlotFrame } from "./EventMarks";
import { eventCountText } from "../core/events";
import { alignOverlay, datasetsOf, measuredSeries, measuredSignals, residual, rms, type Dataset, type MeasuredSeries } from "../core/datasets";
import "./fitting.css";

const COLOURS = ["#1f4e9c", "#d0021b", "#2a9d3a", "#c25e00", "#7b2cbf", "#0096c7", "#6b4226", "#e0218a"];
/** Measured columns are points in colours of their own (not the simulated lines' palette). */
const MEASURED_COLOURS = ["#e07b00", "#00897b", "#8e24aa", "#5d4037"];
const NO_DATASETS: Map<string, Dataset> = new Map();
const SYNC_KEY = "bondstudio-time";
/** The smallest plot area a filling chart keeps (below it, its panel scrolls). */
const MIN_FILL_HEIGHT = 80;

/** An axis tick: short, and exponent form for very small or large values (uPlot rounds 1e-5 to 0). */
export function tick(v: number | null | undefined): string {
  // (a log axis hands uPlot's unlabelled splits over as null)
  if (v === null || v === undefined || !Number.isFinite(v)) return "";
  if (v === 0) return "0";
  const a = Math.abs(v);
  if (a >= 1e-2 && a < 1e5) return String(Number(v.toPrecision(3)));
  return v.toExponential(1);
}

function download(name: string, href: string): void {
  const a = document.createElement("a");
  a.href = href;
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
}

/** One uPlot chart of some signals of a result, on the shared time cursor. */
export function ChartView({
  plot,
  result,
  index,
  seq,
  onCursor,
  viewerTime,
  height = 200,
  testid,
  info,
  datasets = NO_DATASETS,
}: {
  plot: Plot;
  result: SimulationResult;
  index: number;
  seq: number;
  onCursor: (t: number | null) => void;
  viewerTime: number | null;
  /** The chart's height in px, or "fill": as tall as its host (a presenter's panel) leaves room for. */
  height?: number | "fill";
  testid?: string;
  /** The series named for people, with their units (legend, Y axis); by default their names. */
  info?: Record<string, SeriesInfo>;
  /** The model's data sets: a plot's `NAME.COLUMN` signals are drawn from them over the result. */
  datasets?: Map<string, Dataset>;
}) {
  const host = useRef<HTMLDivElement>(null);
  const chart = useRef<uPlot | null>(null);
  const moving = useRef(false); // the cursor is being moved from outside (the 3D view playing)
  // The chart's plot area (uPlot's over layer) and its window, for the run's event marks.
  const [area, setArea] = useState<{ over: HTMLElement; frame: PlotFrame } | null>(null);
  const signals = plot.signals.filter((s) => seriesOf(result, s));
  const overlay = plot.signals.filter((s) => !seriesOf(result, s)).map((s) => measuredSeries(datasets, s)).filter((m): m is MeasuredSeries => m !== undefined);
  const overlayTitles = overlay.map((m) => `${m.signal}${m.unit ? ` [${m.unit}]` : ""} (measured)`);
  // One x for both (uPlot draws every series on it): the result's times and the data's, merged.
  const dataOf = (): uPlot.AlignedData =>
    (overlay.length ? alignOverlay(result.t, signals.map((s) => seriesOf(result, s) ?? []), overlay) : [result.t, ...signals.map((s) => seriesOf(result, s) ?? [])]) as uPlot.AlignedData;
  const about = (s: string): SeriesInfo => info?.[s] ?? { name: s, label: s, quantity: "", unit: null };
  const titles = signals.map((s) => seriesTitle(about(s)));
  const yLabel = info ? axisLabel(signals.map(about)) : "";
  const key = [...signals, "|", ...titles, yLabel, "|", ...overlayTitles].join("|");
  const checksum = useMemo(() => {
    let s = 0;
    for (const name of signals) for (const v of seriesOf(result, name) ?? []) s += Math.abs(v ?? 0);
    return s.toPrecision(8);
  }, [result, key]); // eslint-disable-line react-hooks/exhaustive-deps

  // Where the plot area is and what window it shows (uPlot's hooks call this as they change).
  const frameOf = (u: uPlot) => {
    const over = (u as Partial<uPlot>).over;
    const x = u.scales?.x;
    if (!over || typeof x?.min !== "number" || typeof x.max !== "number") return;
    const frame = { width: over.clientWidth, height: over.clientHeight, min: x.min, max: x.max };
    setArea((a) => (a && a.over === over && a.frame.width === frame.width && a.frame.height === frame.height && a.frame.min === frame.min && a.frame.max === frame.max ? a : { over, frame }));
  };

  useEffect(() => {
    const el = host.current;
    if (!el) return;
    // Filling: the host's height less the legend's (known once the chart is there).
    const sizeNow = (u: uPlot | null) => {
      if (height !== "fill") return height;
      const legend = (u?.root.querySelector(".u-legend") as HTMLElement | null)?.offsetHeight ?? 0;
      return Math.max(MIN_FILL_HEIGHT, el.clientHeight - legend - 4);
    };
    // A filling chart's axes follow the page's type size (presenter mode: the screen's height).
    const axisPx = height === "fill" ? Math.max(11, Math.round(0.8 * parseFloat(getComputedStyle(document.documentElement).fontSize))) : 14;
    const font = `${axisPx}px system-ui`;
    const opts: uPlot.Options = {
      width: Math.max(200, el.clientWidth),
      height: sizeNow(null),
      // The cursor follows the mouse over the plot area's children too (a run's event marks,
      // ui/EventMarks.tsx), not only over the area itself (uPlot's default).
      cursor: { sync: { key: SYNC_KEY, setSeries: false }, drag: { x: true, y: false }, bind: { mousemove: (_u, _area, handler) => (e) => handler(e) } },
      legend: { show: true },
      scales: { x: { time: false } },
      axes: [
        // A filling chart is short: its time axis has no title (the plots' bar says "t = 0…T s").
        height === "fill" ? { size: Math.round(2.7 * axisPx), font } : { label: "t (s)", size: 3 * axisPx, font, labelFont: `bold ${font}` },
        // The Y axis names the quantity and unit of its series ("angle (rad)"), when they have one.
        { size: Math.round(5.6 * axisPx), font, values: (_u: uPlot, splits: number[]) => splits.map(tick), ...(yLabel ? { label: yLabel, labelSize: Math.round(1.5 * axisPx), labelFont: `bold ${font}` } : {}) },
      ],
      series: [
        { label: "t", value: (_u: uPlot, v: number | null) => legendValue(v) },
        ...titles.map((title, i) => ({ label: title, stroke: COLOURS[i % COLOURS.length], width: 2, spanGaps: overlay.length > 0, value: (_u: uPlot, v: number | null) => legendValue(v) })),
        ...overlayTitles.map((title, i) => {
          const colour = MEASURED_COLOURS[i % MEASURED_COLOURS.length];
          return { label: title, stroke: colour, width: 1, dash: [4, 3], paths: () => null, points: { show: true, size: 6, width: 1.5, stroke: colour, fill: "#fff" }, value: (_u: uPlot, v: number | null) => legendValue(v) };
        }),
      ],
      hooks: {
        setScale: [(u: uPlot, scale: string) => scale === "x" && frameOf(u)],
        setSize: [(u: uPlot) => frameOf(u)],
        setCursor: [
          (u: uPlot) => {
            if (moving.current) return;
            const i = u.cursor.idx;
            onCursor(i === null || i === undefined ? null : (u.data[0][i] as number));
          },
        ],
      },
    };
    const data = dataOf();
    chart.current?.destroy();
    chart.current = new uPlot(opts, data, el);
    frameOf(chart.current);
    if (height === "fill") chart.current.setSize({ width: Math.max(200, el.clientWidth), height: sizeNow(chart.current) });
    const ro = new ResizeObserver(() => {
      if (chart.current && el.clientWidth > 0) chart.current.setSize({ width: el.clientWidth, height: sizeNow(chart.current) });
    });
    ro.observe(el);
    return () => {
      ro.disconnect();
      chart.current?.destroy();
      chart.current = null;
      setArea(null);
    };
  }, [key]); // eslint-disable-line react-hooks/exhaustive-deps

  useEffect(() => {
    chart.current?.setData(dataOf());
  }, [result, datasets]); // eslint-disable-line react-hooks/exhaustive-deps

  // The 3D view plays: its time moves the cursor.
  useEffect(() => {
    const u = chart.current;
    if (!u || viewerTime === null) return;
    moving.current = true;
    u.setCursor({ left: u.valToPos(viewerTime, "x"), top: u.bbox.height / devicePixelRatio / 2 });
    moving.current = false;
  }, [viewerTime]);

  const missing = plot.signals.filter((s) => !seriesOf(result, s) && !overlay.some((m) => m.signal === s));
  return (
    <div className={`bs-chart${height === "fill" ? " fill" : ""}`} data-testid={testid ?? `chart-${index}`} data-signals={signals.join(",")} data-measured={overlay.map((m) => m.signal).join(",")} data-measured-points={overlay.reduce((n, m) => n + m.t.length, 0)} data-seq={seq} data-checksum={checksum} data-y-label={yLabel} data-titles={JSON.stringify(titles)}>
      <div ref={host} className="bs-chart-host" />
      {area && result.events && result.events.length > 0 && createPortal(<EventMarks events={result.events} frame={area.frame} end={result.t[result.t.length - 1] ?? area.frame.max} />, area.over)}
      {missing.length > 0 && <p className="bs-muted">Not in the result: {missing.join(", ")}</p>}
    </div>
  );
}

/**
 * An X-Y (phase) plot: the plot's series against the one chosen for x, drawn as an SVG image
 * (core/xyPlot.ts; an image runs nothing, whatever the labels hold).
 */
function XyView({ plot, result, x, info, index }: { plot: Plot; result: SimulationResult; x: string; info: Record<string, SeriesInfo>; index: number }) {
  const host = useRef<HTMLDivElement>(null);
  const [width, setWidth] = useState(480);
  useEffect(() => {
    const el = host.current;
    if (!el) return;
    const ro = new ResizeObserver(() => el.clientWidth > 0 && setWidth(el.clientWidth));
    ro.observe(el);
    return () => ro.disconnect();
  }, []);
  const about = (s: string): SeriesInfo => info[s] ?? { name: s, label: s, quantity: "", unit: null };
  const signals = plot.signals.filter((s) => s !== x && seriesOf(result, s));
  const svg = xyPlotSvg({
    x: { label: axisLabel([about(x)]) + ` — ${about(x).label}`, values: seriesOf(result, x) ?? [] },
    yLabel: axisLabel(signals.map(about)),
    curves: signals.map((s, i) => ({ label: seriesTitle(about(s)), colour: COLOURS[i % COLOURS.length], values: seriesOf(result, s) ?? [] })),
    width: Math.max(240, Math.round(width)),
    height: 300,
  });
  return (
    <div ref={host} className="bs-chart bs-xy" data-testid={`xy-${index}`} data-x={x} data-signals={signals.join(",")}>
      <img alt={`${signals.map((s) => about(s).label).join(", ")} against ${about(x).label}`} src={`data:image/svg+xml;charset=utf-8,${encodeURIComponent(svg)}`} />
    </div>
  );
}

/** The x of a plot: time, or one of the result's series (a phase plot). Not saved with the model. */
function XPicker({ value, names, info, onChange, index }: { value: string; names: string[]; info: Record<string, SeriesInfo>; onChange: (x: string) => void; index: number }) {
  return (
    <label className="bs-x-picker bs-muted" title="Plot against time, or against another signal (an X-Y, phase plot)">
      x:{" "}
      <select data-testid={`xaxis-${index}`} value={value} onChange={(e) => onChange(e.target.value)}>
        <option value="t">time</option>
        {names.map((n) => (
          <option key={n} value={n}>
            {info[n] ? seriesTitle(info[n]) : n}
          </option>
        ))}
      </select>
    </label>
  );
}

function SeriesPicker({ plot, names, measured = [], onChange, index, info }: { plot: Plot; names: string[]; measured?: string[]; onChange: (p: Plot) => void; index: number; info: Record<string, SeriesInfo> }) {
  const [open, setOpen] = useState(false);
  // The model's measured columns (NAME.COLUMN) come last, as a group of their own.
  const groups: [string, string[]][] = open ? [...seriesGroups(names.filter((n) => !measured.includes(n))), ...(measured.length ? [["Measured", measured] as [string, string[]]] : [])] : [];
  const chosen = new Set(plot.signals);
  return (
    <details className="bs-signal-picker" data-testid={`signals-${index}`} onToggle={(e) => setOpen((e.target as HTMLDetailsElement).open)}>
      <summary>Signals ({plot.signals.length})</summary>
      {open && <div className="bs-signal-groups">
        {groups.map(([group, list]) => (
          <fieldset key={group}>
            <legend>{group}</legend>
            {list.map((s) => (
              <label key={s}>
                <input
                  type="checkbox"
                  data-testid={`signal-${index}-${s}`}
                  checked={chosen.has(s)}
                  onChange={(e) => {
                    const next = e.target.checked ? [...plot.signals, s] : plot.signals.filter((x) => x !== s);
                    onChange({ ...plot, signals: next });
                  }}
                />
                {info[s] && info[s].label !== s ? (
                  <span title={s}>
                    {seriesTitle(info[s])} <span className="bs-muted">{s}</span>
                  </span>
                ) : (
                  info[s] ? seriesTitle(info[s]) : s
                )}
              </label>
            ))}
          </fieldset>
        ))}
      </div>}
    </details>
  );
}

/**
 * A measured column's residual: the simulated series read at the measured times (straight lines
 * between its samples) minus the measurement, on the plots' time cursor.
 */
function ResidualView({ result, measured, series, index }: { result: SimulationResult; measured: MeasuredSeries; series: string; index: number }) {
  const host = useRef<HTMLDivElement>(null);
  const values = useMemo(() => residual(result.t, seriesOf(result, series) ?? [], measured), [result, series, measured]);
  useEffect(() => {
    const el = host.current;
    if (!el) return;
    const font = "13px system-ui";
    const u = new uPlot(
      {
        width: Math.max(200, el.clientWidth),
        height: 110,
        cursor: { sync: { key: SYNC_KEY, setSeries: false } },
        legend: { show: true },
        scales: { x: { time: false } },
        axes: [
          { size: 30, font },
          { size: 78, font, values: (_u: uPlot, splits: number[]) => splits.map(tick), label: measured.unit ? `residual (${measured.unit})` : "residual", labelSize: 20, labelFont: `bold ${font}` },
        ],
        series: [
          { label: "t", value: (_u: uPlot, v: number | null) => legendValue(v) },
          { label: `${series} − ${measured.signal}`, stroke: MEASURED_COLOURS[0], width: 1, points: { show: true, size: 4 }, value: (_u: uPlot, v: number | null) => legendValue(v) },
        ],
      },
      [measured.t, values] as uPlot.AlignedData,
      el,
    );
    const ro = new ResizeObserver(() => el.clientWidth > 0 && u.setSize({ width: el.clientWidth, height: 110 }));
    ro.observe(el);
    return () => {
      ro.disconnect();
      u.destroy();
    };
  }, [values, measured, series]);
  const r = rms(values);
  return (
    <div className="bs-chart bs-residual" data-testid={`residual-${index}`} data-measured={measured.signal} data-series={series} data-rms={r ?? ""} data-values={JSON.stringify(values)}>
      <div ref={host} className="bs-chart-host" />
    </div>
  );
}

/** Which simulated series a plot's measured column is compared with (its residual), or none. */
function ComparePicker({ measured, names, value, onChange, index }: { measured: string[]; names: string[]; value: { measured: string; series: string } | undefined; onChange: (v: { measured: string; series: string } | undefined) => void; index: number }) {
  const m = value && measured.includes(value.measured) ? value.measured : measured[0];
  return (
    <label className="bs-compare bs-muted" title="The residual: the simulated series at the measured times minus the measurement">
      residual:{" "}
      {measured.length > 1 && (
        <select data-testid={`compare-measured-${index}`} value={m} onChange={(e) => onChange(value ? { ...value, measured: e.target.value } : undefined)}>
          {measured.map((n) => (
            <option key={n} value={n}>
              {n}
            </option>
          ))}
        </select>
      )}
      {measured.length === 1 && <span>{m} </span>}
      vs{" "}
      <select data-testid={`compare-${index}`} value={value?.series ?? ""} onChange={(e) => onChange(e.target.value ? { measured: m, series: e.target.value } : undefined)}>
        <option value="">none</option>
        {names.map((n) => (
          <option key={n} value={n}>
            {n}
          </option>
        ))}
      </select>
    </label>
  );
}

/** Run warnings shown at first; the rest behind "… and N more". */
const WARNINGS_SHOWN = 3;

/**
 * What the run warned of (its stats' warnings: chattering, sliding, a switch no longer held, an
 * unstable fixed step), listed as the analysis lists its diagnostics: clicking one selects the
 * elements it names.
 */
function RunWarnings({ warnings, store }: { warnings: Diagnostic[]; store: EditorStore }) {
  const [all, setAll] = useState(false);
  const shown = all ? warnings : warnings.slice(0, WARNINGS_SHOWN);
  return (
    <ul className="bs-diagnostic-list bs-run-warnings" data-testid="run-warnings">
      {shown.map((d, i) => (
        <li key={i}>
          <button type="button" className={`bs-diagnostic severity-${d.severity}`} data-testid="run-warning" data-code={d.code} onClick={() => store.select({ elements: d.elements ?? [], bonds: d.bonds ?? [] })}>
            <span className="bs-diagnostic-code">{d.code}</span> {d.message}
            {d.hint && <span className="bs-hint"> {d.hint}</span>}
          </button>
        </li>
      ))}
      {shown.length < warnings.length && (
        <li>
          <button type="button" className="bs-link" data-testid="run-warnings-more" onClick={() => setAll(true)}>
            … and {warnings.length - shown.length} more
          </button>
        </li>
      )}
    </ul>
  );
}

/**
 * Stacked plots over one time axis, with a shared time cursor. The plots are the document's
 * (`plots`: a paper model opens with its figures); with none, the states are shown. With `fill`
 * (presenter mode) they share out the height of their panel, in columns when it is wide.
 */
export const Plots = memo(function Plots({ store, onRun, onStop, fill = false }: { store: EditorStore; onRun: () => Promise<void>; onStop?: () => void; fill?: boolean }) {
  const { plotsOfDoc, datasetsOfDoc, name, empty, elements, bonds, observers, outputs, domain, result, simulationStatus, simulationError, cursorTime, cursorSource, lastLatencyMs, seriesNames, stale, studyInFlight } = useEditorSelector(store, (s) => ({
    plotsOfDoc: s.doc.plots,
    name: s.doc.name,
    elements: s.doc.elements,
    bonds: s.doc.bonds,
    observers: s.doc.observers,
    outputs: s.doc.outputs,
    domain: s.doc.domain,
    empty: s.doc.elements.length === 0,
    result: s.result,
    simulationStatus: s.simulationStatus,
    simulationError: s.simulationError,
    cursorTime: s.cursorTime,
    cursorSource: s.cursorSource,
    lastLatencyMs: s.lastLatencyMs,
    seriesNames: s.seriesNames,
    stale: s.result !== null && s.resultKey !== null && s.resultKey !== resultKey(s.doc),
    studyInFlight: s.studyInFlight ?? null,
    datasetsOfDoc: s.doc.datasets,
  }));
  const runButton = useRef<HTMLButtonElement>(null);
  const stoppable = onStop !== undefined && canStop({ simulating: simulationStatus === "pending", study: studyInFlight });
  const doc = { plots: plotsOfDoc, name };
  const names = seriesNames.length ? seriesNames : result ? Object.keys(result.series) : [];
  const nameKey = names.join("\n");
  // Series named for people (legends, Y axes, pickers): from what the engine reads of the document.
  const info = useMemo(
    () => describeSeries({ ...emptyDocument(), elements, bonds, observers, outputs, domain }, [...new Set([...names, ...plotsOfDoc.flatMap((p) => p.signals)])]),
    [elements, bonds, observers, outputs, domain, nameKey, plotsOfDoc], // eslint-disable-line react-hooks/exhaustive-deps
  );
  const [seq, setSeq] = useState(0);
  useEffect(() => setSeq((s) => s + 1), [result]);
  const plots = doc.plots.length > 0 ? doc.plots : result ? defaultPlots(result) : [];
  const editPlots = (next: Plot[]) => store.apply("Change plots", (d) => setPlots(d, next));
  const datasets = useMemo(() => datasetsOf({ datasets: datasetsOfDoc }), [datasetsOfDoc]);
  const measured = useMemo(() => measuredSignals({ datasets: datasetsOfDoc }), [datasetsOfDoc]);
  const setPlot = (i: number, p: Plot) => {
    editPlots(plots.map((q, j) => (j === i ? p : q)));
    // A signal that the last (partial) result lacks needs a full run (a measured column does not).
    if (result && p.signals.some((s) => !seriesOf(result, s) && !measured.includes(s))) void onRun();
  };
  // Each plot's residual (by index): a measured column against a simulated series. The editor's view only.
  const [compareOf, setCompareOf] = useState<Record<number, { measured: string; series: string } | undefined>>({});
  const hostRef = useRef<HTMLDivElement>(null);
  // Each plot's x (by index): "t", or a series for an X-Y plot. The editor's view only.
  const [xOf, setXOf] = useState<Record<number, string>>({});

  // The plots as one picture for a report: each with its title, its chart (uPlot draws the axes,
  // their labels and units on its canvas) and its legend drawn under it, colour by colour.
  const exportPng = () => {
    // A chart is uPlot's canvas (device pixels); an X-Y plot its image (its legend is in it).
    const dpr = window.devicePixelRatio || 1;
    const charts = [...(hostRef.current?.querySelectorAll<HTMLElement>(".bs-plot") ?? [])].flatMap((el) => {
      const chart = el.querySelector<HTMLElement>(".bs-chart");
      const canvas = el.querySelector("canvas");
      const img = el.querySelector<HTMLImageElement>(".bs-xy img");
      if (!chart || (!canvas && !img)) return [];
      const size = canvas ? { w: canvas.width, h: canvas.height } : { w: Math.round(img!.clientWidth * dpr), h: Math.round(img!.clientHeight * dpr) };
      return [{ el, chart, picture: (canvas ?? img)!, size }];
    });
    if (charts.length === 0) return;
    const px = (v: number) => Math.round(v * dpr);
    const titleH = px(26);
    const legendRow = px(20);
    const pad = px(12);
    const w = Math.max(...charts.map((c) => c.size.w)) + 2 * pad;
    const blocks = charts.map((c) => {
      const titles = JSON.parse(c.chart.dataset.titles ?? "[]") as string[];
      return { ...c, titles, title: c.el.querySelector(".bs-plot-head strong")?.textContent ?? "", height: titleH + c.size.h + legendRow * Math.ceil(titles.length / 2) + pad };
    });
    const out = document.createElement("canvas");
    out.width = w;
    out.height = blocks.reduce((s, b) => s + b.height, 0) + pad;
    const ctx = out.getContext("2d")!;
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, out.width, out.height);
    let y = pad;
    for (const b of blocks) {
      ctx.fillStyle = "#111";
      ctx.textBaseline = "middle";
      ctx.font = `600 ${px(15)}px system-ui, sans-serif`;
      ctx.fillText(b.title, pad, y + titleH / 2);
      ctx.drawImage(b.picture, pad, y + titleH, b.size.w, b.size.h);
      let ly = y + titleH + b.size.h + legendRow / 2;
      ctx.font = `${px(13)}px system-ui, sans-serif`;
      b.titles.forEach((t, i) => {
        const x = pad + (i % 2) * ((w - 2 * pad) / 2);
        ctx.fillStyle = COLOURS[i % COLOURS.length];
        ctx.fillRect(x, ly - px(2), px(18), px(4));
        ctx.fillStyle = "#222";
        ctx.fillText(t, x + px(24), ly);
        if (i % 2 === 1) ly += legendRow;
      });
      y += b.height;
    }
    download(fileNameFor(doc.name, "png"), out.toDataURL("image/png"));
  };

  return (
    <section className={`bs-plots${fill ? " fill" : ""}`} data-testid="plots" data-status={simulationStatus}>
      <header className="bs-plots-bar">
        <button ref={runButton} type="button" className="bs-primary" data-testid="run" onClick={onRun} disabled={empty}>
          ▶ Run
        </button>
        {stoppable && (
          <StopButton
            testid="run-stop"
            title={simulationStatus === "pending" ? "Stop the run: show what it computed so far" : "Stop the study: keep the points that ran"}
            onStop={() => {
              onStop();
              runButton.current?.focus(); // (the Stop button goes away: the keyboard stays beside it)
            }}
          />
        )}
        <span className="bs-muted" data-testid="simulation-status" data-stopped-at={result?.stoppedAt} title={runStatusText(simulationStatus, result)}>
          {runStatusText(simulationStatus, result)}
          {lastLatencyMs !== null && simulationStatus === "ok" ? ` · ${Math.round(lastLatencyMs)} ms` : ""}
        </span>
        {result?.eventCount && simulationStatus !== "pending" ? (
          <span className="bs-muted" data-testid="event-count" data-count={result.eventCount} data-listed={result.events?.length ?? 0} title="Where the run's laws switched: the ticks at the top of each plot (a band: held on a switch)">
            {eventCountText(result.events?.length ?? 0, result.eventCount)}
          </span>
        ) : null}
        {stale && simulationStatus !== "pending" && (
          <span className="bs-stale" data-testid="stale" title="The model changed since this result: Run again">
            out of date
          </span>
        )}
        {cursorTime !== null && <span data-testid="time-cursor">t = {cursorTime.toPrecision(4)} s</span>}
        <span className="bs-spacer" />
        <button type="button" onClick={() => editPlots([...plots, { title: `Plot ${plots.length + 1}`, signals: [] }])} data-testid="add-plot">
          + Plot
        </button>
        <button type="button" disabled={!result} data-testid="export-csv" onClick={async () => {
            if (store.getState().result?.partial) await onRun(); // export every signal, not only the plotted ones
            const r = store.getState().result;
            if (r) {
              // each header with the unit its plot shows (thetaA [rad]), as the CLI's CSV has
              const info = describeSeries({ ...emptyDocument(), elements, bonds, observers, outputs, domain }, Object.keys(r.series));
              download(fileNameFor(doc.name, "csv"), "data:text/csv;charset=utf-8," + encodeURIComponent(resultToCsv(r, (n) => own(info, n)?.unit)));
            }
          }}>
          CSV
        </button>
        <button type="button" disabled={!result} data-testid="export-png" onClick={exportPng}>
          PNG
        </button>
      </header>
      {simulationStatus === "error" && (
        <p className="bs-error" data-testid="simulation-error">
          {simulationError}
        </p>
      )}
      {result?.warnings && result.warnings.length > 0 && simulationStatus !== "pending" && <RunWarnings warnings={result.warnings} store={store} />}
      <div ref={hostRef} className="bs-plot-stack">
        {plots.map((p, i) => (
          <div key={i} className="bs-plot" data-testid={`plot-${i}`}>
            <div className="bs-plot-head">
              <strong>{p.title}</strong>
              {p.figure && <span className="bs-muted"> ({p.figure})</span>}
              <SeriesPicker plot={p} names={names.length ? names : p.signals} measured={measured} index={i} info={info} onChange={(q) => setPlot(i, q)} />
              {result && p.signals.some((s) => measured.includes(s)) && (
                <ComparePicker measured={p.signals.filter((s) => measured.includes(s))} names={names} value={compareOf[i]} index={i} onChange={(v) => setCompareOf({ ...compareOf, [i]: v })} />
              )}
              {result && <XPicker value={xOf[i] ?? "t"} names={names} info={info} index={i} onChange={(x) => setXOf({ ...xOf, [i]: x })} />}
              <button type="button" className="bs-link" onClick={() => editPlots(plots.filter((_, j) => j !== i))}>
                remove
              </button>
            </div>
            {result && (xOf[i] ?? "t") !== "t" && seriesOf(result, xOf[i]) && <XyView plot={p} result={result} x={xOf[i]} info={info} index={i} />}
            {result && ((xOf[i] ?? "t") === "t" || !seriesOf(result, xOf[i])) && <ChartView plot={p} result={result} index={i} seq={seq} info={info} datasets={datasets} height={fill ? "fill" : undefined} viewerTime={cursorSource === "viewer" ? cursorTime : null} onCursor={(t) => {
                  if (t !== null && t !== store.getState().cursorTime) store.set({ cursorTime: t, cursorSource: "plot" });
                }} />}
            {result && (() => {
              const c = compareOf[i];
              const m = c && p.signals.includes(c.measured) ? measuredSeries(datasets, c.measured) : undefined;
              return c && m && seriesOf(result, c.series) ? <ResidualView result={result} measured={m} series={c.series} index={i} /> : null;
            })()}
          </div>
        ))}
      </div>
    </section>
  );
});
