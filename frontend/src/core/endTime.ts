/**
 * A new model's end time from its time constants (issue #13): about five times the slowest time
 * scale the linearised model has (`time_scales.slowest` of POST /api/linearize: 1/|Re| of a real
 * eigenvalue, the period of an oscillatory pair), rounded to a 1, 2 or 5 times a power of ten
 * and kept between 1 ms and 1000 s, so a run shows the whole response instead of its first
 * second. Pure; api/endTime.ts asks the engine and sets it.
 */

/** The end times a chosen one stays between, in seconds. */
export const END_TIME_BOUNDS = { min: 1e-3, max: 1000 } as const;

/** How many slowest time scales a chosen end time spans. */
export const TIME_SCALES_SHOWN = 5;

/** The number of the form 1, 2 or 5 times a power of ten nearest to `x` (on a log scale). */
export function niceNumber(x: number): number {
  const k = Math.floor(Math.log10(x));
  let best = 1;
  let bestDistance = Infinity;
  for (const [m, e] of [[1, k], [2, k], [5, k], [1, k + 1]] as const) {
    const c = Number((m * 10 ** e).toPrecision(12));
    const d = Math.abs(Math.log(x / c));
    if (d < bestDistance) [best, bestDistance] = [c, d];
  }
  return best;
}

/**
 * The end time chosen for a model whose slowest time scale is `slowest` seconds, or null when
 * it has none (no states, or only pure integrators: eigenvalue 0).
 */
export function chosenEndTime(slowest: number | null | undefined): number | null {
  if (typeof slowest !== "number" || !Number.isFinite(slowest) || slowest <= 0) return null;
  const t = niceNumber(TIME_SCALES_SHOWN * slowest);
  return Math.min(END_TIME_BOUNDS.max, Math.max(END_TIME_BOUNDS.min, t));
}

/** A time for people: `20 s`, `5 ms`, `0.2 s`. */
export function timeText(seconds: number): string {
  if (seconds < 0.1) return `${Number((seconds * 1000).toPrecision(3))} ms`;
  return `${Number(seconds.toPrecision(3))} s`;
}
