/**
 * An X-Y (phase) plot as a standalone SVG: one series against another (a joint angle against its
 * rate), each curve in data order, with ticks and both axes labelled. A pure function, so tests read
 * it; the plots panel shows it as an image (nothing in it runs). User text is XML-escaped.
 */

import { xmlEscape } from "./graphSvg";

export interface XyCurve {
  label: string;
  colour: string;
  values: (number | null)[];
}

export interface XyPlotSpec {
  x: { label: string; values: (number | null)[] };
  /** The Y axis' label (quantity and unit). */
  yLabel: string;
  curves: XyCurve[];
  width: number;
  height: number;
}

/** Round ticks over [lo, hi]: steps of 1, 2 or 5 times a power of ten, about `count` of them. */
export function niceTicks(lo: number, hi: number, count = 5): number[] {
  if (!Number.isFinite(lo) || !Number.isFinite(hi)) return [];
  if (hi - lo < 1e-300) return [lo];
  const raw = (hi - lo) / count;
  const p = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * p).find((s) => s >= raw) ?? 10 * p;
  const out: number[] = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : Number(v.toPrecision(12)));
  return out;
}

const fmt = (v: number) => {
  const a = Math.abs(v);
  return v === 0 ? "0" : a >= 1e-2 && a < 1e5 ? String(Number(v.toPrecision(3))) : v.toExponential(1);
};
const r = (v: number) => String(Math.round(v * 10) / 10);

function extent(values: (number | null)[][]): [number, number] {
  let lo = Infinity;
  let hi = -Infinity;
  for (const list of values) for (const v of list) if (v !== null && Number.isFinite(v)) [lo, hi] = [Math.min(lo, v), Math.max(hi, v)];
  if (lo === Infinity) return [0, 1];
  if (hi - lo < Math.max(1e-12, Math.abs(hi) * 1e-9)) return [lo - 1, hi + 1];
  const pad = (hi - lo) * 0.04;
  return [lo - pad, hi + pad];
}

/** The X-Y plot as an SVG document (points where either value is missing break the curve). */
export function xyPlotSvg(spec: XyPlotSpec): string {
  const { width, height } = spec;
  const left = 70;
  const right = 16;
  const top = 12;
  const bottom = 46 + 18 * Math.ceil(spec.curves.length / 2);
  const plotW = Math.max(10, width - left - right);
  const plotH = Math.max(10, height - top - bottom);
  const [x0, x1] = extent([spec.x.values]);
  const [y0, y1] = extent(spec.curves.map((c) => c.values));
  const sx = (v: number) => left + ((v - x0) / (x1 - x0)) * plotW;
  const sy = (v: number) => top + plotH - ((v - y0) / (y1 - y0)) * plotH;
  const parts: string[] = [`<rect x="0" y="0" width="${width}" height="${height}" fill="#fff"/>`];
  for (const t of niceTicks(x0, x1)) {
    parts.push(`<line x1="${r(sx(t))}" y1="${top}" x2="${r(sx(t))}" y2="${top + plotH}" stroke="#e5e7eb"/>`);
    parts.push(`<text x="${r(sx(t))}" y="${top + plotH + 16}" text-anchor="middle">${fmt(t)}</text>`);
  }
  for (const t of niceTicks(y0, y1)) {
    parts.push(`<line x1="${left}" y1="${r(sy(t))}" x2="${left + plotW}" y2="${r(sy(t))}" stroke="#e5e7eb"/>`);
    parts.push(`<text x="${left - 6}" y="${r(sy(t))}" text-anchor="end" dominant-baseline="central">${fmt(t)}</text>`);
  }
  parts.push(`<rect x="${left}" y="${top}" width="${plotW}" height="${plotH}" fill="none" stroke="#9ca3af"/>`);
  parts.push(`<text class="x-label" x="${r(left + plotW / 2)}" y="${top + plotH + 34}" text-anchor="middle" font-weight="700">${xmlEscape(spec.x.label)}</text>`);
  parts.push(`<text class="y-label" transform="translate(14 ${r(top + plotH / 2)}) rotate(-90)" text-anchor="middle" font-weight="700">${xmlEscape(spec.yLabel)}</text>`);
  spec.curves.forEach((c, k) => {
    let d = "";
    let pen = false;
    for (let i = 0; i < Math.min(c.values.length, spec.x.values.length); i++) {
      const x = spec.x.values[i];
      const y = c.values[i];
      if (x === null || y === null || !Number.isFinite(x) || !Number.isFinite(y)) {
        pen = false;
        continue;
      }
      d += `${pen ? "L" : "M"}${r(sx(x))} ${r(sy(y))} `;
      pen = true;
    }
    parts.push(`<path class="curve" d="${d.trim()}" fill="none" stroke="${xmlEscape(c.colour)}" stroke-width="2"/>`);
    const lx = left + (k % 2) * (plotW / 2);
    const ly = top + plotH + 52 + 18 * Math.floor(k / 2);
    parts.push(`<rect x="${lx}" y="${ly - 2}" width="16" height="4" fill="${xmlEscape(c.colour)}"/><text class="legend" x="${lx + 22}" y="${ly}" dominant-baseline="central">${xmlEscape(c.label)}</text>`);
  });
  return (
    `<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" viewBox="0 0 ${width} ${height}" font-family="system-ui, sans-serif" font-size="12" fill="#222">` +
    parts.join("") +
    `</svg>`
  );
}
