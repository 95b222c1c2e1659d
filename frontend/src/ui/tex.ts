/**
 * KaTeX, set up for LaTeX that carries user text (a junction's label, names). Nothing in it may
 * act: `trust: false` turns `\href`, `\url`, `\includegraphics` and the `\html...` commands into
 * plain red text, `strict` refuses the HTML extensions and other non-LaTeX input (only characters
 * KaTeX has no metrics for, as in a label `θ`, are let through), and `maxExpand`/`maxSize` bound a
 * `\def` loop or a huge `\rule`. The backend already escapes labels (`\text{...}`); this is the
 * second line.
 */

import katex, { type KatexOptions } from "katex";

/** Macro expansions allowed per equation: a long state equation uses none; 1000 is KaTeX's default. */
export const MAX_EXPAND = 200;
/** Largest box size, in em: equations are a few em tall; stops `\rule{1e6em}{1e6em}`. */
export const MAX_SIZE = 50;

/** KaTeX's complaints about a character it has no glyph or metrics for: harmless, let through. */
const CHARACTER_CODES = new Set(["unknownSymbol", "unicodeTextInMathMode", "symbolNotInFont"]);
const strict: KatexOptions["strict"] = (code: string) => (CHARACTER_CODES.has(code) ? "ignore" : "error");

/** Options for every equation: nothing trusted, strict, bounded. */
export const SAFE_KATEX: KatexOptions = { throwOnError: false, trust: false, strict, maxExpand: MAX_EXPAND, maxSize: MAX_SIZE, output: "html" };

/** An equation (or one term of it) as HTML; a bad one comes back as its source, escaped, in red. */
export function renderTex(latex: string, displayMode: boolean): string {
  return katex.renderToString(latex, { ...SAFE_KATEX, displayMode });
}
