/**
 * Where a run switched (issue #15), the pure part: the events a simulation's answer lists in its
 * stats (a law's `where`, `step`, `sign`, `max`, comparisons flipping), read defensively (the
 * schema types stats as a plain dictionary), and the marks a time plot draws for them: a tick at
 * the plot's top edge for each switch, a band for each interval the state was held on a switch
 * (a "slide" until its "leave": a mass stuck by Coulomb friction; an end stop's "rest" until its
 * "leave", its "impact"s being ticks), their tooltips as plain text
 * and the status line's count. No React here; ui/EventMarks.tsx draws the marks.
 */

import type { Diagnostic, RunEvent, RunNotes } from "../api/wire";
import { shortTime } from "./stopping";

export type { RunEvent, RunNotes };

/**
 * What an event is: a relation flipped, the state began sliding on its switch, or let go of it;
 * an end stop's impact, or its body coming to rest on the stop (until it leaves).
 */
export type EventKind = RunEvent["kind"];

const KINDS: readonly string[] = ["switch", "slide", "leave", "impact", "rest"];

function strings(v: unknown): string[] {
  return Array.isArray(v) ? v.filter((s): s is string => typeof s === "string") : [];
}

/** One listed event, or null when the entry is not one (a wrong type, a time that is not finite). */
function eventOf(v: unknown): RunEvent | null {
  if (typeof v !== "object" || v === null) return null;
  const e = v as Record<string, unknown>;
  if (typeof e.t !== "number" || !Number.isFinite(e.t) || typeof e.relation !== "string") return null;
  const kind = typeof e.kind === "string" && KINDS.includes(e.kind) ? (e.kind as EventKind) : "switch";
  return { t: e.t, element: typeof e.element === "string" ? e.element : null, relation: e.relation, now: e.now === true, kind };
}

function warningOf(v: unknown): Diagnostic | null {
  if (typeof v !== "object" || v === null) return null;
  const d = v as Record<string, unknown>;
  if (typeof d.code !== "string" || typeof d.message !== "string") return null;
  return {
    code: d.code,
    message: d.message,
    severity: typeof d.severity === "string" ? d.severity : "warning",
    elements: strings(d.elements),
    bonds: strings(d.bonds),
    ...(typeof d.field === "string" ? { field: d.field } : {}),
    ...(typeof d.hint === "string" ? { hint: d.hint } : {}),
  };
}

/**
 * The events and warnings of a simulation's `stats` (anything else reads as none): the events in
 * time order, the count at least as many as listed.
 */
export function runNotesOf(stats: unknown): RunNotes {
  const s = typeof stats === "object" && stats !== null ? (stats as Record<string, unknown>) : {};
  const events = (Array.isArray(s.events) ? s.events : []).map(eventOf).filter((e): e is RunEvent => e !== null);
  events.sort((a, b) => a.t - b.t);
  const count = typeof s.event_count === "number" && Number.isFinite(s.event_count) ? Math.floor(s.event_count) : 0;
  const warnings = (Array.isArray(s.warnings) ? s.warnings : []).map(warningOf).filter((d): d is Diagnostic => d !== null);
  return { events, eventCount: Math.max(count, events.length), warnings };
}

/** The time window a plot shows and its plot area's width in CSS px. */
export interface TimeFrame {
  min: number;
  max: number;
  width: number;
}

/** A time's x in the plot area (a linear time axis, as uPlot's `valToPos`), in CSS px. */
export function timeToX(t: number, frame: TimeFrame): number {
  const span = frame.max - frame.min;
  return span > 0 ? ((t - frame.min) / span) * frame.width : 0;
}

/** A switch's tick: where it is drawn, and the event. */
export interface EventTick {
  x: number;
  event: RunEvent;
}

/** An interval the state was held on a switch: from its slide to its leave (null: to the run's end). */
export interface EventBand {
  x0: number;
  x1: number;
  from: RunEvent;
  to: RunEvent | null;
}

/** Past this many ticks on one plot they are drawn as one path, with a tooltip for the nearest. */
export const MANY_EVENTS = 200;

/**
 * The marks of a plot: a tick for each switch inside the window shown, a band for each slide
 * with the next leave of the same element and relation (one that never lets go runs to `end`,
 * the run's last time), clipped to the window; marks wholly outside it are left out.
 */
export function eventMarks(events: RunEvent[], frame: TimeFrame, end: number): { ticks: EventTick[]; bands: EventBand[] } {
  const inside = (t: number) => t >= frame.min && t <= frame.max;
  const clip = (x: number) => Math.min(frame.width, Math.max(0, x));
  const ticks: EventTick[] = [];
  const bands: EventBand[] = [];
  const open = new Map<string, RunEvent>();
  const close = (from: RunEvent, to: RunEvent | null) => {
    const t1 = to ? to.t : end;
    if (t1 < frame.min || from.t > frame.max) return;
    bands.push({ x0: clip(timeToX(from.t, frame)), x1: clip(timeToX(t1, frame)), from, to });
  };
  for (const e of events) {
    const key = JSON.stringify([e.element, e.relation]);
    if (e.kind === "switch" || e.kind === "impact") {
      if (inside(e.t)) ticks.push({ x: timeToX(e.t, frame), event: e });
    } else if (e.kind === "slide" || e.kind === "rest") {
      if (!open.has(key)) open.set(key, e);
    } else {
      const from = open.get(key);
      if (from) {
        close(from, e);
        open.delete(key);
      }
    }
  }
  for (const from of open.values()) close(from, null);
  return { ticks, bands: bands.sort((a, b) => a.x0 - b.x0) };
}

/** "floor: " before a relation, or nothing for a relation of no element. */
function whose(e: RunEvent): string {
  return e.element === null ? "" : `${e.element}: `;
}

/** A mark's tooltip (plain text, rendered as text): "t = 0.4515 s · floor: floor.q < 0 → true". */
export function eventText(e: RunEvent): string {
  const at = `t = ${shortTime(e.t)} s · ${whose(e)}${e.relation}`;
  if (e.kind === "slide") return `${at} held (sliding on the switch)`;
  if (e.kind === "impact") return `${at} impact`;
  if (e.kind === "rest") return `${at} at rest on the stop`;
  if (e.kind === "leave") return `${at} let go → ${e.now}`;
  return `${at} → ${e.now}`;
}

/** A band's tooltip: "held from t = 0 s to 0.3649 s · friction: b2.f > 0". */
export function bandText(b: EventBand): string {
  const to = b.to ? `${shortTime(b.to.t)} s` : "the end";
  return `held from t = ${shortTime(b.from.t)} s to ${to} · ${whose(b.from)}${b.from.relation}`;
}

/** The status line's count: "6 switching events", "1 switching event", "1000 of 4711 switching events"; "" for none. */
export function eventCountText(listed: number, count: number): string {
  if (count <= 0) return "";
  const noun = count === 1 ? "switching event" : "switching events";
  return listed < count ? `${listed} of ${count} ${noun}` : `${count} ${noun}`;
}

/** The ticks as one SVG path of vertical strokes `height` long (ticks at the same pixel drawn once). */
export function ticksPath(ticks: EventTick[], height: number): string {
  const xs = [...new Set(ticks.map((k) => Math.round(k.x) + 0.5))].sort((a, b) => a - b);
  return xs.map((x) => `M${x} 0v${height}`).join("");
}

/** The tick nearest to x (ticks in x order), or null when there are none. */
export function nearestTick(ticks: EventTick[], x: number): EventTick | null {
  if (ticks.length === 0) return null;
  let lo = 0;
  let hi = ticks.length - 1;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (ticks[mid].x < x) lo = mid + 1;
    else hi = mid;
  }
  const before = ticks[Math.max(0, lo - 1)];
  return Math.abs(before.x - x) <= Math.abs(ticks[lo].x - x) ? before : ticks[lo];
}

/** How near the pointer (px) a tick must be for its tooltip to show. */
export const NEAR = 6;

/**
 * The mark under the pointer at x along the top strip: the nearest tick within `near` px, else
 * the band that holds x, else null.
 */
export function markAt(ticks: EventTick[], bands: EventBand[], x: number, near = NEAR): { tick: EventTick } | { band: EventBand } | null {
  const k = nearestTick(ticks, x);
  if (k && Math.abs(k.x - x) <= near) return { tick: k };
  const band = bands.find((b) => x >= b.x0 && x <= Math.max(b.x1, b.x0 + 1));
  return band ? { band } : null;
}
