import { memo, useCallback, useEffect, useRef, useState } from "react";
import uPlot from "uplot";
import "uplot/dist/uPlot.min.css";
import { frequencyApi } from "../api/frequency";
import {
  bodeCurves,
  defaultInput,
  defaultOutput,
  hertz,
  keepChoice,
  modeElements,
  modeRows,
  modeStates,
  niceTicks,
  zeroToRounding,
  noteText,
  operatingPoint,
  outputChoices,
  poleZeroBounds,
  responseOf,
  shortValue,
  sourceIds,
  type Complex,
  type FrequencyMode,
  type FrequencyResponse,
  type Linearization,
} from "../core/frequency";
import type { ModelDocument } from "../core/document";
import { resultKey } from "../core/results";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";
import { tick } from "./Plots";
import { viewerSession } from "./View3D";
import "./frequency.css";

/** Milliseconds a change waits before it is linearised (a slider drag makes many). */
const BODE_SYNC = "bondstudio-bode";

/** An axis tick's text; uPlot leaves out some ticks of a log axis as null. */
const ticks = (_u: uPlot, splits: (number | null)[]) => splits.map(tick);

type Status = "idle" | "pending" | "ok" | "error";

/**
 * The frequency domain of the open model (issue #14): the model linearised about an operating
 * point (`POST /api/linearize`), drawn as a Bode plot of the chosen output's response to the
 * chosen input (magnitude in dB, phase in degrees, log frequency), a pole-zero map and a table
 * of the modes. Computed only while the tab is shown, again after every change of the model (a
 * slider pull): at once, or, while an answer is on its way, the newest change right after it. A mode's row lights
 * its storage elements on the graph and plays the mode in the 3D view. Names are React text.
 */
export const FrequencyPanel = memo(function FrequencyPanel({ store }: { store: EditorStore }) {
  const { doc, empty, analysisOk, states } = useEditorSelector(store, (s) => ({
    doc: s.doc,
    empty: s.doc.elements.length === 0,
    analysisOk: s.analysis?.ok ?? null,
    states: s.analysis?.states,
  }));
  const stateNames = (states ?? []).map((s) => s.name);
  const inputs = sourceIds(doc);
  const outputs = outputChoices(doc, stateNames);
  const [inputChoice, setInput] = useState<string | null>(null);
  const [outputChoice, setOutput] = useState<string | null>(null);
  const [atKind, setAtKind] = useState<"t" | "equilibrium">("t");
  const [atT, setAtT] = useState(0);
  const input = keepChoice(inputChoice, inputs, defaultInput(doc));
  const output = keepChoice(outputChoice, outputs, defaultOutput(doc, stateNames));
  const { answer, status, error, seq } = useLinearization(store, doc, input, output, atKind, atT, !empty && analysisOk !== false);
  const response = responseOf(answer, input, output);
  const [chosen, setChosen] = useState<number | null>(null);
  const [amplitude, setAmplitude] = useState(0.05);
  const rows = answer ? modeRows(answer.modes) : [];
  const mode = chosen !== null ? (rows[chosen] ?? null) : null;
  const play = usePlayMode(store, atKind, atT, answer?.at?.state);
  useModeOverlay(store, mode, doc);
  const replay = useRef<ReturnType<typeof setTimeout> | null>(null);
  useEffect(() => () => void (replay.current && clearTimeout(replay.current)), []);

  const choose = (i: number) => {
    const next = chosen === i ? null : i;
    setChosen(next);
    if (next !== null && rows[next]) play(rows[next], amplitude);
  };
  // A new amplitude plays the chosen mode again, once the range input rests for a moment.
  const changeAmplitude = (a: number) => {
    setAmplitude(a);
    if (replay.current) clearTimeout(replay.current);
    if (mode) replay.current = setTimeout(() => play(mode, a), 250);
  };

  return (
    <section className="bs-frequency" data-testid="frequency-panel" data-status={status} data-seq={seq}>
      <header className="bs-plots-bar bs-frequency-bar">
        <Chooser label="input" testid="freq-input" value={input} options={inputs} onChange={setInput} empty="no source" />
        <Chooser label="output" testid="freq-output" value={output} options={outputs} onChange={setOutput} empty="no state" />
        <label className="bs-muted">
          operating point{" "}
          <select data-testid="freq-at" value={atKind} onChange={(e) => setAtKind(e.target.value === "equilibrium" ? "equilibrium" : "t")}>
            <option value="t">state at t</option>
            <option value="equilibrium">equilibrium</option>
          </select>
        </label>
        {atKind === "t" && (
          <label className="bs-muted">
            t ={" "}
            <input type="number" data-testid="freq-at-t" min={0} step="any" value={atT} onChange={(e) => setAtT(Number(e.target.value))} /> s
          </label>
        )}
        <span className="bs-muted" data-testid="freq-status">
          {statusText(status, answer, empty, analysisOk)}
        </span>
      </header>
      {status === "error" && error && (
        <p className="bs-error" data-testid="freq-error">
          {error}
        </p>
      )}
      {answer && (
        <div className="bs-frequency-body">
          <div className="bs-frequency-bode">
            {response ? <Bode frequency={answer.frequency} response={response} seq={seq} /> : <p className="bs-muted">No response of this output to this input.</p>}
          </div>
          <PoleZeroMap poles={response?.poles.length ? response.poles : answer.eigenvalues} zeros={response?.zeros ?? []} />
          <ModesTable rows={rows} chosen={chosen} doc={doc} onChoose={choose} amplitude={amplitude} onAmplitude={changeAmplitude} hasScene={!!doc.scene} />
        </div>
      )}
      {answer && (answer.notes?.length ?? 0) > 0 && (
        <ul className="bs-frequency-notes" data-testid="freq-notes">
          {answer.notes?.map((n, i) => <li key={i}>{noteText(n)}</li>)}
        </ul>
      )}
    </section>
  );
});

function statusText(status: Status, answer: Linearization | null, empty: boolean, analysisOk: boolean | null): string {
  if (empty) return "An empty model has no frequency response.";
  if (analysisOk === false) return "Fix the model's errors first.";
  if (status === "pending") return "Linearising…";
  if (!answer) return "";
  return `${answer.states.length} states, ${answer.modes.length} modes; ω = ${shortValue(answer.frequency[0], 3)}…${shortValue(answer.frequency[answer.frequency.length - 1], 3)} rad/s`;
}

/** A select of names (React text), or a muted word when there is none. */
function Chooser({ label, testid, value, options, onChange, empty }: { label: string; testid: string; value: string | null; options: string[]; onChange: (v: string) => void; empty: string }) {
  return (
    <label className="bs-muted">
      {label}{" "}
      {options.length === 0 ? (
        <em data-testid={testid}>{empty}</em>
      ) : (
        <select data-testid={testid} value={value ?? ""} onChange={(e) => onChange(e.target.value)}>
          {options.map((o) => (
            <option key={o} value={o}>
              {o}
            </option>
          ))}
        </select>
      )}
    </label>
  );
}

/**
 * The linearisation of the document with the chosen input, output and operating point, kept
 * current the way a slider needs it: a change is asked for at once when no request is on its
 * way; while one is, only the newest change waits, and is asked for as soon as that answer is in
 * (no debounce: a slider move shows its Bode plot one round trip later, and a drag is followed
 * at the rate the server answers). An answer to a request the panel no longer wants is dropped.
 */
function useLinearization(store: EditorStore, doc: ModelDocument, input: string | null, output: string | null, atKind: "t" | "equilibrium", atT: number, enabled: boolean) {
  const [answer, setAnswer] = useState<Linearization | null>(null);
  const [status, setStatus] = useState<Status>("idle");
  const [error, setError] = useState<string | null>(null);
  const [seq, setSeq] = useState(0);
  const running = useRef<AbortController | null>(null);
  const waiting = useRef(false);
  const latest = useRef(0);
  const key = `${resultKey(doc)}|${input}|${output}|${atKind}|${atT}`;
  const choice = useRef({ input, output, atKind, atT });
  choice.current = { input, output, atKind, atT };

  const compute = useCallback(async () => {
    if (running.current) {
      waiting.current = true; // asked for once the answer on its way is in
      return;
    }
    const id = ++latest.current;
    const ctl = new AbortController();
    running.current = ctl;
    setStatus("pending");
    const c = choice.current;
    try {
      const a = await frequencyApi.linearize(store.getState().doc, { inputs: c.input ? [c.input] : [], outputs: c.output ? [c.output] : [], at: operatingPoint(c.atKind, c.atT) }, ctl.signal);
      if (id !== latest.current || ctl.signal.aborted) return;
      setAnswer(a);
      setSeq((n) => n + 1);
      setStatus("ok");
      setError(null);
    } catch (e) {
      if (id !== latest.current || ctl.signal.aborted) return;
      setStatus("error");
      setError((e as Error).message);
    } finally {
      if (running.current === ctl) running.current = null;
      if (waiting.current && !ctl.signal.aborted) {
        waiting.current = false;
        void compute();
      }
    }
  }, [store]);

  useEffect(() => {
    if (enabled) void compute();
  }, [key, enabled, compute]);
  useEffect(
    () => () => {
      latest.current++;
      running.current?.abort();
    },
    [],
  );
  return { answer, status, error, seq };
}

/** Plays a mode in this tab's 3D view (when the model has a scene); errors go to the editor's message. */
function usePlayMode(store: EditorStore, atKind: "t" | "equilibrium", atT: number, state: Record<string, number> | undefined) {
  return useCallback(
    (mode: FrequencyMode, amplitude: number) => {
      const doc = store.getState().doc;
      if (!doc.scene) return;
      frequencyApi
        .playMode(viewerSession(), doc, { at: operatingPoint(atKind, atT), state, eigenvalue: mode.eigenvalue, shape: mode.shape, amplitude })
        .catch((e) => store.notify(`3D view: ${(e as Error).message}`, "error"));
    },
    [store, atKind, atT, state],
  );
}

/** The chosen mode's storage elements lit on the graph (overlay mode "modes"); cleared when none is chosen or the tab closes. */
function useModeOverlay(store: EditorStore, mode: FrequencyMode | null, doc: ModelDocument) {
  const elements = mode ? modeElements(mode, doc).join("\n") : "";
  useEffect(() => {
    const current = store.getState().overlay;
    if (elements) {
      if (current?.mode !== "exercise" && current?.mode !== "steps") store.set({ overlay: { mode: "modes", elements: elements.split("\n") } });
    } else if (current?.mode === "modes") store.set({ overlay: null });
  }, [elements, store]);
  useEffect(() => () => void (store.getState().overlay?.mode === "modes" && store.set({ overlay: null })), [store]);
}

/** The Bode plot: magnitude (dB) over phase (degrees), log frequency axis, one cursor and its read-out. */
function Bode({ frequency, response, seq }: { frequency: number[]; response: FrequencyResponse; seq: number }) {
  const [w, mag, phase] = bodeCurves(frequency, response);
  const [at, setAt] = useState<number | null>(null);
  const i = at !== null && at >= 0 && at < w.length ? at : null;
  const finiteMag = mag.filter((v): v is number => v !== null);
  return (
    <div className="bs-bode" data-testid="freq-bode" data-seq={seq} data-points={w.length} data-db-max={finiteMag.length ? Math.max(...finiteMag).toFixed(3) : ""}>
      <div className="bs-plot-head">
        <strong>
          Bode plot: {response.output} / {response.input}
        </strong>
        <span className="bs-muted bs-bode-readout" data-testid="freq-readout">
          {i === null
            ? "move over the plot for a read-out"
            : `f = ${shortValue(hertz(w[i]))} Hz (ω = ${shortValue(w[i])} rad/s), |G| = ${shortValue(mag[i])} dB, phase = ${shortValue(phase[i])}°`}
        </span>
      </div>
      <BodeChart x={w} y={mag} label="|G| (dB)" title="magnitude (dB)" colour="#1f4e9c" testid="freq-magnitude" onCursor={setAt} xLabel={false} />
      <BodeChart x={w} y={phase} label="phase (°)" title="phase (°)" colour="#d0021b" testid="freq-phase" onCursor={setAt} xLabel />
    </div>
  );
}

/** One of the Bode plot's two charts (uPlot, log x), its cursor synced with the other. */
function BodeChart({ x, y, label, title, colour, testid, onCursor, xLabel }: { x: number[]; y: (number | null)[]; label: string; title: string; colour: string; testid: string; onCursor: (i: number | null) => void; xLabel: boolean }) {
  const host = useRef<HTMLDivElement>(null);
  const chart = useRef<uPlot | null>(null);
  useEffect(() => {
    const el = host.current;
    if (!el) return;
    const font = "13px system-ui";
    const opts: uPlot.Options = {
      width: Math.max(240, el.clientWidth),
      height: xLabel ? 126 : 100,
      cursor: { sync: { key: BODE_SYNC, setSeries: false }, drag: { x: false, y: false } },
      legend: { show: false },
      // The frequency axis spans the grid (not whole decades); the Y axes tick every ~14 px (short charts).
      scales: { x: { time: false, distr: 3, log: 10, range: (_u: uPlot, lo: number | null, hi: number | null): uPlot.Range.MinMax => [lo, hi] } },
      axes: [
        { ...(xLabel ? { label: "ω (rad/s)", labelFont: `bold ${font}`, size: 40 } : { size: 28 }), font, values: ticks },
        { label, labelFont: `bold ${font}`, labelSize: 20, size: 62, font, space: 14, values: ticks },
      ],
      series: [{ label: "ω" }, { label: title, stroke: colour, width: 2 }],
      hooks: { setCursor: [(u: uPlot) => onCursor(u.cursor.idx ?? null)] },
    };
    chart.current?.destroy();
    chart.current = new uPlot(opts, [x, y], el);
    const ro = new ResizeObserver(() => chart.current && el.clientWidth > 0 && chart.current.setSize({ width: el.clientWidth, height: opts.height }));
    ro.observe(el);
    return () => {
      ro.disconnect();
      chart.current?.destroy();
      chart.current = null;
    };
  }, [label]); // eslint-disable-line react-hooks/exhaustive-deps
  useEffect(() => {
    chart.current?.setData([x, y]);
  }, [x, y]);
  const values = y.filter((v): v is number => v !== null);
  return <div ref={host} className="bs-chart bs-bode-chart" data-testid={testid} data-values={values.length} data-first={values.length ? values[0].toFixed(4) : ""} />;
}

const PZ_W = 220;
const PZ_H = 170;
const PZ_M = { left: 44, right: 8, top: 8, bottom: 30 };

/** The pole-zero map: re and im axes (1/s), x for each pole, o for each zero (an SVG of numbers only). */
function PoleZeroMap({ poles, zeros }: { poles: Complex[]; zeros: Complex[] }) {
  const b = poleZeroBounds([...poles, ...zeros]);
  const sx = (re: number) => PZ_M.left + ((re - b.re[0]) / (b.re[1] - b.re[0])) * (PZ_W - PZ_M.left - PZ_M.right);
  const sy = (im: number) => PZ_M.top + ((b.im[1] - im) / (b.im[1] - b.im[0])) * (PZ_H - PZ_M.top - PZ_M.bottom);
  const r = 4;
  return (
    <figure className="bs-pz" data-testid="freq-pz" data-poles={poles.length} data-zeros={zeros.length}>
      <figcaption className="bs-muted">Poles (×) and zeros (○)</figcaption>
      <svg width={PZ_W} height={PZ_H} role="img" aria-label={`${poles.length} poles and ${zeros.length} zeros`}>
        <rect x={PZ_M.left} y={PZ_M.top} width={PZ_W - PZ_M.left - PZ_M.right} height={PZ_H - PZ_M.top - PZ_M.bottom} className="bs-pz-frame" />
        {niceTicks(b.re[0], b.re[1], 4).map((v) => (
          <g key={`x${v}`}>
            <line x1={sx(v)} x2={sx(v)} y1={PZ_M.top} y2={PZ_H - PZ_M.bottom} className={v === 0 ? "bs-pz-axis" : "bs-pz-grid"} />
            <text x={sx(v)} y={PZ_H - PZ_M.bottom + 12} textAnchor="middle">
              {tick(v)}
            </text>
          </g>
        ))}
        {niceTicks(b.im[0], b.im[1], 4).map((v) => (
          <g key={`y${v}`}>
            <line x1={PZ_M.left} x2={PZ_W - PZ_M.right} y1={sy(v)} y2={sy(v)} className={v === 0 ? "bs-pz-axis" : "bs-pz-grid"} />
            <text x={PZ_M.left - 3} y={sy(v) + 4} textAnchor="end">
              {tick(v)}
            </text>
          </g>
        ))}
        <text x={(PZ_W + PZ_M.left) / 2} y={PZ_H - 3} textAnchor="middle" className="bs-pz-label">
          Re (1/s)
        </text>
        <text x={10} y={(PZ_H - PZ_M.bottom) / 2} textAnchor="middle" className="bs-pz-label" transform={`rotate(-90 10 ${(PZ_H - PZ_M.bottom) / 2})`}>
          Im (rad/s)
        </text>
        {poles.map(([re, im], i) => (
          <path key={`p${i}`} data-testid="freq-pole" d={`M${sx(re) - r},${sy(im) - r}L${sx(re) + r},${sy(im) + r}M${sx(re) - r},${sy(im) + r}L${sx(re) + r},${sy(im) - r}`} className="bs-pz-pole" />
        ))}
        {zeros.map(([re, im], i) => (
          <circle key={`z${i}`} data-testid="freq-zero" cx={sx(re)} cy={sy(im)} r={r} className="bs-pz-zero" />
        ))}
      </svg>
    </figure>
  );
}

/** The modes: natural frequency in Hz and rad/s, damping ratio, the states that take part; a row plays its mode. */
function ModesTable({ rows, chosen, doc, onChoose, amplitude, onAmplitude, hasScene }: { rows: FrequencyMode[]; chosen: number | null; doc: ModelDocument; onChoose: (i: number) => void; amplitude: number; onAmplitude: (a: number) => void; hasScene: boolean }) {
  const fastest = Math.max(0, ...rows.map((m) => m.frequency));
  return (
    <div className="bs-modes">
      <div className="bs-plot-head">
        <strong>Modes</strong>
        {hasScene && (
          <label className="bs-muted" title="Largest turn of a link while a mode plays in the 3D view">
            amplitude{" "}
            <input type="range" data-testid="freq-amplitude" min={0.01} max={0.5} step={0.01} value={amplitude} onChange={(e) => onAmplitude(Number(e.target.value))} /> {amplitude.toFixed(2)} rad
          </label>
        )}
      </div>
      <table className="bs-modes-table" data-testid="freq-modes">
        <thead>
          <tr>
            <th>#</th>
            <th>f (Hz)</th>
            <th>ω (rad/s)</th>
            <th title="Damping ratio ζ">ζ</th>
            <th title="The states taking part (a tenth of the largest participation or more); their elements are lit on the graph">states taking part</th>
          </tr>
        </thead>
        <tbody>
          {rows.map((m, i) => (
            <ModeRow key={i} mode={m} index={i} chosen={chosen === i} doc={doc} onChoose={onChoose} fastest={fastest} />
          ))}
        </tbody>
      </table>
      {rows.length === 0 && <p className="bs-muted">No modes: the model has no states.</p>}
    </div>
  );
}

function ModeRow({ mode, index, chosen, doc, onChoose, fastest }: { mode: FrequencyMode; index: number; chosen: boolean; doc: ModelDocument; onChoose: (i: number) => void; fastest: number }) {
  const elements = modeElements(mode, doc);
  const w = zeroToRounding(mode.frequency, fastest);
  return (
    <tr data-testid={`freq-mode-${index}`} data-frequency-hz={hertz(mode.frequency)} data-elements={elements.join(",")} className={chosen ? "chosen" : ""} aria-selected={chosen} tabIndex={0} title="Light its storage elements on the graph and play it in the 3D view" onClick={() => onChoose(index)} onKeyDown={(e) => (e.key === "Enter" || e.key === " ") && onChoose(index)}>
      <td>{index + 1}</td>
      <td className="num">{shortValue(hertz(w))}</td>
      <td className="num">{shortValue(w)}</td>
      <td className="num">{shortValue(mode.damping, 3)}</td>
      <td>{modeStates(mode).join(", ")}</td>
    </tr>
  );
}
