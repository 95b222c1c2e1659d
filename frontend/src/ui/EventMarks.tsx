import { useState, type KeyboardEvent, type MouseEvent } from "react";
import { bandText, eventMarks, eventText, markAt, MANY_EVENTS, ticksPath, type EventTick, type RunEvent } from "../core/events";
import "./events.css";

/** A switch's tick at the plot's top edge, in px; the pointer finds marks in a strip a little taller. */
const TICK = 9;
const STRIP = 14;

/** The plot area a chart draws in (CSS px) and the time window it shows. */
export interface PlotFrame {
  width: number;
  height: number;
  min: number;
  max: number;
}

/** The tooltip shown: its text (rendered as a text node) and the x it points at. */
interface Tip {
  text: string;
  x: number;
}

/**
 * Where a run switched, drawn over a time plot's area (core/events.ts computes the marks): a short
 * tick at the top edge for each switch and a light band for each interval held on a switch, in
 * the muted colour, under which the curves stay visible. Only a strip along the top takes the
 * pointer (and passes it on: the chart's cursor still follows the mouse there): it shows the
 * tooltip of the tick nearest to the pointer, or of the band under it, as text (element ids and
 * relations are user text). Each tick and band takes the keyboard focus and shows its tooltip;
 * past MANY_EVENTS ticks they are one path, focused as one and stepped through with the arrow keys.
 */
export function EventMarks({ events, frame, end }: { events: RunEvent[]; frame: PlotFrame; end: number }) {
  const [tip, setTip] = useState<Tip | null>(null);
  const [focused, setFocused] = useState(0);
  const { ticks, bands } = eventMarks(events, frame, end);
  if (frame.width <= 0 || frame.height <= 0 || (ticks.length === 0 && bands.length === 0)) return null;
  const many = ticks.length > MANY_EVENTS;
  const show = (text: string, x: number) => setTip({ text, x });
  const hide = () => setTip(null);
  const showTick = (k: EventTick) => show(eventText(k.event), k.x);
  const point = (e: MouseEvent<SVGRectElement>) => {
    const box = e.currentTarget.getBoundingClientRect();
    const hit = markAt(ticks, bands, e.clientX - box.left);
    if (!hit) hide();
    else if ("tick" in hit) showTick(hit.tick);
    else show(bandText(hit.band), hit.band.x0);
  };
  const step = (e: KeyboardEvent, by: number) => {
    e.preventDefault();
    const i = Math.min(ticks.length - 1, Math.max(0, focused + by));
    setFocused(i);
    showTick(ticks[i]);
  };
  const place = tip && tip.x > 0.7 * frame.width ? " left" : tip && tip.x < 0.3 * frame.width ? " right" : "";
  return (
    <div className="bs-event-marks" data-testid="event-marks" data-ticks={ticks.length} data-bands={bands.length} data-mode={many ? "path" : "marks"}>
      <svg width={frame.width} height={frame.height}>
        {bands.map((b, i) => (
          <g key={`b${i}`} data-testid="event-band" data-from={b.from.t} data-to={b.to?.t ?? end} tabIndex={0} aria-label={bandText(b)} onFocus={() => show(bandText(b), b.x0)} onBlur={hide}>
            <rect className="bs-event-band" x={b.x0} y={0} width={Math.max(1, b.x1 - b.x0)} height={frame.height} />
          </g>
        ))}
        {many ? (
          <g
            data-testid="event-path-marks"
            tabIndex={0}
            aria-label={`${ticks.length} switching events: the arrow keys step through them`}
            onFocus={() => showTick(ticks[Math.min(focused, ticks.length - 1)])}
            onBlur={hide}
            onKeyDown={(e) => (e.key === "ArrowRight" ? step(e, 1) : e.key === "ArrowLeft" ? step(e, -1) : undefined)}
          >
            <path className="bs-event-tick" data-testid="event-path" d={ticksPath(ticks, TICK)} />
          </g>
        ) : (
          ticks.map((k, i) => (
            <g key={`t${i}`} data-testid="event-mark" data-t={k.event.t} tabIndex={0} aria-label={eventText(k.event)} onFocus={() => showTick(k)} onBlur={hide}>
              <line className="bs-event-tick" x1={k.x} x2={k.x} y1={0} y2={TICK} />
            </g>
          ))
        )}
        <rect className="bs-event-hit" data-testid="event-strip" x={0} y={0} width={frame.width} height={STRIP} onMouseMove={point} onMouseLeave={hide} />
      </svg>
      {tip && (
        <div className={`bs-event-tip${place}`} data-testid="event-tip" role="tooltip" style={{ left: tip.x, top: STRIP + 2 }}>
          {tip.text}
        </div>
      )}
    </div>
  );
}
