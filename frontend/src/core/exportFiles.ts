/**
 * Files the editor hands to the browser: the bond graph as SVG or PNG (the PNG is the same SVG
 * drawn onto a canvas, so both show the same picture), the state equations as a LaTeX document.
 * Browser-only (Blob, an `<a download>`, an Image and a canvas); the pictures and texts
 * themselves are built by pure functions (`graphSvg.ts`, `latexDocument.ts`) that tests read.
 */

import { bondGraphSvg, svgSize } from "./graphSvg";
import { equationsDocument } from "./latexDocument";
import { fileNameFor } from "./results";
import type { EditorState } from "./store";

/** Pixels per SVG unit in the PNG: twice the screen's, sharp enough for a slide. */
export const PNG_SCALE = 2;

/** Hand a blob to the browser as a download of that name. */
export function saveBlob(name: string, blob: Blob): void {
  const url = URL.createObjectURL(blob);
  const a = document.createElement("a");
  a.href = url;
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/** An SVG drawn onto a white canvas at `scale`, as a PNG blob. */
export async function svgToPng(svg: string, scale = PNG_SCALE): Promise<Blob> {
  const { width, height } = svgSize(svg);
  const image = new Image();
  const url = URL.createObjectURL(new Blob([svg], { type: "image/svg+xml" }));
  try {
    image.src = url;
    await image.decode();
    const canvas = document.createElement("canvas");
    canvas.width = Math.ceil(width * scale);
    canvas.height = Math.ceil(height * scale);
    const ctx = canvas.getContext("2d")!;
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.drawImage(image, 0, 0, canvas.width, canvas.height);
    return await new Promise<Blob>((resolve, reject) => canvas.toBlob((b) => (b ? resolve(b) : reject(new Error("no PNG"))), "image/png"));
  } finally {
    URL.revokeObjectURL(url);
  }
}

/** The graph on screen as an SVG file. */
export function exportGraphSvg(state: EditorState): void {
  const svg = bondGraphSvg(state.doc, state.analysis);
  saveBlob(fileNameFor(state.doc.name, "svg"), new Blob([svg], { type: "image/svg+xml" }));
}

/** The graph on screen as a PNG file (the SVG, drawn). */
export async function exportGraphPng(state: EditorState): Promise<void> {
  const png = await svgToPng(bondGraphSvg(state.doc, state.analysis));
  saveBlob(fileNameFor(state.doc.name, "png"), png);
}

/** The state equations and definitions of the last analysis as a `.tex` file. */
export function exportEquationsTex(state: EditorState): void {
  const tex = equationsDocument(state.doc.name, state.analysis?.equations ?? [], state.analysis?.definitions ?? []);
  saveBlob(fileNameFor(state.doc.name, "tex"), new Blob([tex], { type: "application/x-tex" }));
}
