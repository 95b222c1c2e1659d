/**
 * Exports (issue #13): the bond graph downloaded as SVG (a valid SVG with every element's label
 * and every causal stroke) and as PNG, an equation's LaTeX copied with one click, the equations
 * as a LaTeX document, plots whose Y axes name quantity and unit (screenshot at 1280x720), and an
 * X-Y (phase) plot.
 */
import { expect, test, type Page } from "@playwright/test";
import { readFileSync } from "node:fs";
import { editorState, openFresh, openLibrary } from "./helpers";

async function download(page: Page, testid: string): Promise<{ name: string; bytes: Buffer }> {
  const downloading = page.waitForEvent("download");
  await page.getByTestId(testid).click();
  const file = await downloading;
  return { name: file.suggestedFilename(), bytes: readFileSync(await file.path()) };
}

test("the bond graph as SVG and PNG, the equations as LaTeX", async ({ page, context }) => {
  await context.grantPermissions(["clipboard-read", "clipboard-write"]);
  await openFresh(page);
  await openLibrary(page, "active_prosthesis");
  await expect(page.locator("[data-testid^=copy-latex-]").first()).toBeVisible();

  // SVG: parsed in the browser, no parser error, every element's label and every bond's stroke.
  const svg = await download(page, "action-export-svg");
  expect(svg.name).toMatch(/\.svg$/);
  const expected = await editorState<{ labels: string[]; bonds: number; strokes: number }>(
    page,
    `(s) => ({ labels: s.doc.elements.map((e) => e.type === "0" || e.type === "1" ? e.type : e.type + ": " + (e.label || e.id)), bonds: s.doc.bonds.length, strokes: Object.keys(s.analysis.causality).length })`,
  );
  const read = await page.evaluate((text) => {
    const xml = new DOMParser().parseFromString(text, "image/svg+xml");
    return {
      errors: xml.getElementsByTagName("parsererror").length,
      root: xml.documentElement.nodeName,
      texts: [...xml.getElementsByTagName("text")].map((t) => t.textContent ?? ""),
      bonds: xml.querySelectorAll("g.bond").length,
      strokes: xml.querySelectorAll("path.causal-stroke").length,
    };
  }, svg.bytes.toString("utf8"));
  expect(read.errors).toBe(0);
  expect(read.root).toBe("svg");
  for (const label of expected.labels) expect(read.texts).toContain(label);
  expect(read.bonds).toBe(expected.bonds);
  expect(read.strokes).toBe(expected.strokes);
  expect(expected.strokes).toBeGreaterThan(0);

  // PNG: the same picture drawn on a canvas.
  const png = await download(page, "action-export-graph-png");
  expect(png.name).toMatch(/\.png$/);
  expect(png.bytes.subarray(1, 4).toString()).toBe("PNG");
  expect(png.bytes.length).toBeGreaterThan(5000);

  // One equation's LaTeX on the clipboard: its source, not KaTeX's rendered text.
  const first = page.locator("[data-testid^=copy-latex-]").first();
  const latex = (await first.getAttribute("data-latex"))!;
  expect(latex).toMatch(/\\dot|\\frac|=/);
  await first.click();
  await expect(first).toHaveText("copied");
  expect(await page.evaluate(() => navigator.clipboard.readText())).toBe(latex);

  // The whole set as a LaTeX document.
  const tex = await download(page, "action-export-tex");
  expect(tex.name).toMatch(/\.tex$/);
  const body = tex.bytes.toString("utf8");
  expect(body).toContain("\\documentclass{article}");
  expect(body).toContain(latex);
  const states = await editorState<number>(page, "(s) => s.analysis.equations.length");
  expect(body.match(/\\begin\{equation\}/g)).toHaveLength(states);
});

test("plots name their series for people and label their Y axes (1280x720)", async ({ page }) => {
  await page.setViewportSize({ width: 1280, height: 720 });
  await openFresh(page);
  await openLibrary(page, "active_prosthesis");
  await page.getByTestId("run").click();
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok");
  await expect(page.getByTestId("chart-0")).toHaveAttribute("data-y-label", "angle (rad)");
  await expect(page.getByTestId("chart-0").locator(".u-legend")).toContainText("thetaA [rad]");
  await expect(page.getByTestId("chart-0").locator(".u-legend")).not.toContainText("-0 ");
  await page.getByTestId("plots").screenshot({ path: "/tmp/pw-h11-shots/plots-1280x720.png" });
  await page.screenshot({ path: "/tmp/pw-h11-shots/editor-1280x720.png" });
  const png = await download(page, "export-png");
  expect(png.bytes.subarray(1, 4).toString()).toBe("PNG");

  // A phase plot: the joint angles against the active joint's rate.
  await page.getByTestId("xaxis-0").selectOption("omegaA");
  await expect(page.getByTestId("xy-0")).toHaveAttribute("data-signals", "thetaA,thetaP");
  const img = page.getByTestId("xy-0").locator("img");
  await expect(img).toBeVisible();
  expect(await img.evaluate((el: HTMLImageElement) => el.naturalWidth)).toBeGreaterThan(200);
  await page.getByTestId("plots").screenshot({ path: "/tmp/pw-h11-shots/xy-1280x720.png" });
  // The plots' PNG takes the X-Y plot too (its image, drawn in place of a chart).
  const withXy = await download(page, "export-png");
  expect(withXy.bytes.subarray(1, 4).toString()).toBe("PNG");
  expect(withXy.bytes.length).toBeGreaterThan(5000);
});
