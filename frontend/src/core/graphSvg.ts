/**
 * The bond graph as a standalone SVG picture (a paper's figure, a slide): built from the document
 * and the analysis with the bond glyphs of `geometry.ts`, never scraped from the page, so that it
 * is the same in a test as in the browser. Every user text (labels, ids, the model's name) is
 * escaped for XML, and characters XML 1.0 forbids are dropped.
 *
 * Boxes are sized from their label's length (the canvas measures them; a picture cannot), at the
 * canvas' scale (`LAYOUT_SCALE`), so the picture looks like the editor's graph.
 */

import type { Analysis } from "../api/wire";
import { elementLabel, positionOf, type ModelDocument, type Point } from "./document";
import { BOND_WIDTHS, causalKind, glyphOptions, LAYOUT_SCALE, routedBondGlyph, vectorBondLines, type Box, type CausalKind } from "./geometry";
import { own } from "./keys";

/** Characters XML 1.0 does not allow anywhere, not even escaped (controls but tab, LF and CR; lone surrogates; U+FFFE/F). */
// eslint-disable-next-line no-control-regex
const NOT_XML = /[\u0000-\u0008\u000B\u000C\u000E-\u001F\uFFFE\uFFFF]|[\uD800-\uDBFF](?![\uDC00-\uDFFF])|(?<![\uD800-\uDBFF])[\uDC00-\uDFFF]/g;

/** Text as XML character data or an attribute value: `& < > " '` escaped, forbidden characters dropped. */
export function xmlEscape(text: string): string {
  return text
    .replace(NOT_XML, "")
    .replace(/&/g, "&amp;")
    .replace(/</g, "&lt;")
    .replace(/>/g, "&gt;")
    .replace(/"/g, "&quot;")
    .replace(/'/g, "&apos;");
}

/** Colours of the causal kinds on paper: black where all is well, as the canvas where it is not. */
const KIND_INK: Record<CausalKind, string> = { integral: "#111", derivative: "#c25e00", conflict: "#d0021b", unknown: "#6b7280" };

/** Type size of the labels (px); a character of system-ui at 15 px is about 8.5 px wide (measured in Chromium, 15 px). */
const FONT_PX = 15;
const CHAR_PX = 8.5;
/** A box's padding around its label, its height, and the margin around the whole picture (px). */
const BOX_PAD = 14;
const BOX_HEIGHT = 34;
const MARGIN = 30;
/** Spacing of the fallback grid for elements without a position (document units, as layouts space them). */
const GRID = 110;

/** An element's box on the picture: its centre from the layout (or a grid place), its size from its label. */
function boxes(doc: ModelDocument): Map<string, Box & { label: string; junction: boolean }> {
  const out = new Map<string, Box & { label: string; junction: boolean }>();
  doc.elements.forEach((e, i) => {
    const junction = e.type === "0" || e.type === "1";
    const label = junction ? e.type : elementLabel(e);
    const width = Math.max(junction ? 30 : 44, Math.round(label.length * CHAR_PX + 2 * BOX_PAD));
    const height = junction ? 30 : BOX_HEIGHT;
    const p = positionOf(doc, e.id) ?? { x: (i % 5) * GRID, y: Math.floor(i / 5) * GRID };
    // A layout position is the top-left of the canvas node (see canvas/flowModel.ts).
    out.set(e.id, { cx: p.x * LAYOUT_SCALE + width / 2, cy: p.y * LAYOUT_SCALE + height / 2, width, height, label, junction });
  });
  return out;
}

function text(at: Point, content: string, extra = ""): string {
  return `<text x="${r(at.x)}" y="${r(at.y)}" text-anchor="middle" dominant-baseline="central"${extra}>${xmlEscape(content)}</text>`;
}

const r = (v: number) => String(Math.round(v * 10) / 10);

/**
 * The whole bond graph as an SVG document: one `<g class="element">` per element (box and
 * label; a junction's caption below it), one `<g class="bond">` per bond (line or a vector bond's
 * two lines, half-arrow, causal stroke where the analysis puts it, the bond's id), a title.
 */
export function bondGraphSvg(doc: ModelDocument, analysis: Analysis | null): string {
  const w = BOND_WIDTHS.editor;
  const placed = boxes(doc);
  const parts: string[] = [];
  const seen: Point[] = [];
  for (const b of doc.bonds) {
    const from = placed.get(b.from);
    const to = placed.get(b.to);
    if (!from || !to) continue;
    const end = own(analysis?.causality, b.id);
    const vector = (b.dimension ?? 1) > 1;
    const g = routedBondGlyph(from, to, end === "from" || end === "to" ? end : null, [], glyphOptions(w, vector));
    if (!g) continue;
    const ink = KIND_INK[causalKind(b.id, analysis?.causality, analysis?.diagnostics)];
    const lines = vector ? vectorBondLines(g.start, g.end, g.normal, w.line) : [g.line];
    const paint = `stroke="${ink}" fill="none" stroke-linecap="round"`;
    parts.push(
      `<g class="bond" data-bond="${xmlEscape(b.id)}">` +
        lines.map((d) => `<path d="${d}" ${paint} stroke-width="${w.line}"/>`).join("") +
        `<path d="${g.halfArrow}" ${paint} stroke-width="${w.line}"/>` +
        (g.stroke ? `<path class="causal-stroke" d="${g.stroke}" ${paint} stroke-width="${w.stroke}"/>` : "") +
        text(g.labelAt, vector ? `${b.id} [${b.dimension}]` : b.id, ` class="bond-id" font-size="${FONT_PX - 3}" fill="#555"`) +
        `</g>`,
    );
    seen.push(g.start, g.end, g.labelAt);
  }
  for (const e of doc.elements) {
    const box = placed.get(e.id)!;
    const x = box.cx - box.width / 2;
    const y = box.cy - box.height / 2;
    const frame = box.junction
      ? `<circle cx="${r(box.cx)}" cy="${r(box.cy)}" r="${box.height / 2}" fill="#fff" stroke="#111" stroke-width="1.5"/>`
      : `<rect x="${r(x)}" y="${r(y)}" width="${box.width}" height="${box.height}" rx="6" fill="#fff" stroke="#111" stroke-width="1.5"/>`;
    const caption = box.junction && e.label ? text({ x: box.cx, y: box.cy + box.height / 2 + 12 }, e.label, ` font-size="${FONT_PX - 3}" fill="#555"`) : "";
    parts.push(`<g class="element" data-element="${xmlEscape(e.id)}">${frame}${text({ x: box.cx, y: box.cy }, box.label, ` font-weight="${box.junction ? 700 : 500}"`)}${caption}</g>`);
    seen.push({ x, y }, { x: x + box.width, y: y + box.height + (caption ? 24 : 0) });
  }
  const xs = seen.map((p) => p.x);
  const ys = seen.map((p) => p.y);
  const minX = (xs.length ? Math.min(...xs) : 0) - MARGIN;
  const minY = (ys.length ? Math.min(...ys) : 0) - MARGIN - 24; // room for the title
  const width = Math.max(120, (xs.length ? Math.max(...xs) : 0) + MARGIN - minX);
  const height = Math.max(80, (ys.length ? Math.max(...ys) : 0) + MARGIN - minY);
  return (
    `<?xml version="1.0" encoding="UTF-8"?>\n` +
    `<svg xmlns="http://www.w3.org/2000/svg" width="${r(width)}" height="${r(height)}" viewBox="${r(minX)} ${r(minY)} ${r(width)} ${r(height)}" ` +
    `font-family="system-ui, 'Helvetica Neue', Arial, sans-serif" font-size="${FONT_PX}">\n` +
    `<title>${xmlEscape(doc.name)}</title>\n` +
    `<rect x="${r(minX)}" y="${r(minY)}" width="${r(width)}" height="${r(height)}" fill="#fff"/>\n` +
    `<text x="${r(minX + MARGIN / 2)}" y="${r(minY + MARGIN / 2 + 6)}" font-size="${FONT_PX - 1}" fill="#333" font-weight="600">${xmlEscape(doc.name)}</text>\n` +
    parts.join("\n") +
    `\n</svg>\n`
  );
}

/** The size an SVG of `bondGraphSvg` declares (px), to draw it on a canvas. */
export function svgSize(svg: string): { width: number; height: number } {
  const m = /<svg[^>]*\swidth="([\d.]+)"\s+height="([\d.]+)"/.exec(svg);
  return m ? { width: Number(m[1]), height: Number(m[2]) } : { width: 800, height: 600 };
}
