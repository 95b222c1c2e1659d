/**
 * The state equations as LaTeX to take away: one equation's source (what its copy button puts on
 * the clipboard) and the whole set as a standalone document (`pdflatex` with amsmath only).
 *
 * The equations' LaTeX comes from the server, which already writes every label as `\text{...}`
 * with LaTeX's special characters escaped; the model's name is user text and is escaped here.
 */

/** An equation of `/api/analyze` as far as this module reads it. */
export interface LatexEquation {
  latex: string;
  state?: string | null;
  name?: string | null;
}

const SPECIAL: Record<string, string> = {
  "\\": "\\textbackslash{}",
  "{": "\\{",
  "}": "\\}",
  $: "\\$",
  "&": "\\&",
  "#": "\\#",
  "%": "\\%",
  _: "\\_",
  "^": "\\textasciicircum{}",
  "~": "\\textasciitilde{}",
};

/** Plain text as LaTeX text: the ten special characters escaped, line breaks and controls made spaces. */
export function latexText(text: string): string {
  // eslint-disable-next-line no-control-regex
  return text.replace(/[\u0000-\u001F\u007F]/g, " ").replace(/[\\{}$&#%_^~]/g, (c) => SPECIAL[c]);
}

/** One equation as it goes on the clipboard: its LaTeX source, trimmed. */
export function equationLatex(e: LatexEquation): string {
  return e.latex.trim();
}

/**
 * The whole equation set as a LaTeX document: the state equations numbered (one `equation`
 * each, labelled `eq:<state>`), then the definitions they use, unnumbered.
 */
export function equationsDocument(modelName: string, equations: LatexEquation[], definitions: LatexEquation[] = []): string {
  const label = (e: LatexEquation, i: number) => (e.state ?? `state${i + 1}`).replace(/[^A-Za-z0-9.:-]/g, "-");
  const lines = [
    "\\documentclass{article}",
    "\\usepackage{amsmath}",
    "\\usepackage{amssymb}",
    `\\title{${latexText(modelName || "Model")}: state equations}`,
    "\\date{}",
    "\\begin{document}",
    "\\maketitle",
    "",
    "\\section*{State equations}",
  ];
  if (equations.length === 0) lines.push("No state equations.");
  for (const [i, e] of equations.entries()) {
    lines.push("\\begin{equation}", `  ${equationLatex(e)}`, `  \\label{eq:${label(e, i)}}`, "\\end{equation}");
  }
  if (definitions.length > 0) {
    lines.push("", "\\section*{Definitions}");
    for (const d of definitions) lines.push("\\begin{equation*}", `  ${equationLatex(d)}`, "\\end{equation*}");
  }
  lines.push("", "\\end{document}", "");
  return lines.join("\n");
}
