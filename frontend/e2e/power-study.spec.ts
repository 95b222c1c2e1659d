import { expect, test } from "@playwright/test";
import { keepScreenshot, openFresh, openLibrary, setField } from "./helpers";

test("power view of the active prosthesis: four power series, energies by role, the balance closes", async ({ page }) => {
  await page.setViewportSize({ width: 1600, height: 1200 });
  await openFresh(page);
  await openLibrary(page, "active_prosthesis");
  await page.getByTestId("tab-power").click();
  const view = page.getByTestId("power-view");
  await expect(view).toHaveAttribute("data-status", "ok", { timeout: 30_000 });

  const chart = page.getByTestId("power-chart");
  await expect(chart).toHaveAttribute("data-signals", "input,external,stored,dissipated");
  await expect(chart.locator("canvas")).toBeVisible();
  for (const role of ["input", "external", "stored", "dissipated"]) await expect(chart.locator(".u-legend")).toContainText(role);
  await expect(page.getByTestId("power-elements-chart").locator("canvas")).toBeVisible();

  // The table: energies of each element with its role; alpha < 1 so the NCTF draws from outside.
  await expect(page.getByTestId("power-row-tauA")).toHaveAttribute("data-role", "input");
  await expect(page.getByTestId("power-row-NCA")).toHaveAttribute("data-role", "external");
  await expect(page.getByTestId("power-row-JA")).toHaveAttribute("data-role", "stored");
  await expect(page.getByTestId("power-row-RjA")).toHaveAttribute("data-role", "dissipated");

  const balance = page.getByTestId("power-balance");
  await expect(balance).toContainText(/balance error .* of the input energy/);
  const rel = Number(await balance.getAttribute("data-relative-error"));
  expect(Number.isFinite(rel)).toBe(true);
  expect(Math.abs(rel)).toBeLessThan(1e-6);
  await expect(balance).toHaveClass(/ok/);
  await page.waitForTimeout(300);
  await keepScreenshot(page, "power-view.png");

  // alpha = 1: the device is passive, no outside supply; the view follows the change by itself.
  await setField(page, "parameter-value-alpha", "1");
  await expect(page.getByTestId("power-total-external").locator("td.num")).toHaveText(/^(0|-?\d(\.\d+)?e-(9|[1-9]\d))$/, { timeout: 30_000 });
  await expect(page.getByTestId("power-view")).toHaveAttribute("data-status", "ok");
  expect(Math.abs(Number(await balance.getAttribute("data-relative-error")))).toBeLessThan(1e-6);

  // Back to the plots: they are still there.
  await page.getByTestId("tab-plots").click();
  await expect(page.getByTestId("plots")).toBeVisible();
});

test("a 3-point study of KP: tracking error thetaA - thetaP, progress to the end, a line plot", async ({ page }) => {
  await page.setViewportSize({ width: 1600, height: 1200 });
  await openFresh(page);
  await openLibrary(page, "active_prosthesis");
  await page.getByTestId("tab-study").click();
  const panel = page.getByTestId("study-panel");
  await expect(panel).toBeVisible();

  await page.getByTestId("study-parameter-0").selectOption("KP");
  await page.getByTestId("study-spacing-0").selectOption("linear");
  await page.getByTestId("study-start-0").fill("2");
  await page.getByTestId("study-stop-0").fill("50");
  await page.getByTestId("study-count-0").fill("3");
  await page.getByTestId("study-measure-kind").selectOption("max_abs_difference");
  await page.getByTestId("study-signal").selectOption("thetaA");
  await page.getByTestId("study-other").selectOption("thetaP");
  await expect(page.getByTestId("study-run")).toContainText("3 runs");

  await page.getByTestId("study-run").click();
  const bar = page.getByTestId("study-progress");
  await expect(bar).toHaveAttribute("data-total", "3");
  await expect(bar).toHaveAttribute("data-status", "done", { timeout: 60_000 });
  await expect(bar).toHaveAttribute("data-done", "3");
  await expect(bar).toHaveAttribute("aria-valuenow", "3");

  const line = page.getByTestId("study-line");
  await expect(line).toHaveAttribute("data-points", "3");
  await expect(line.locator("canvas")).toBeVisible();
  const values = JSON.parse((await line.getAttribute("data-values"))!) as number[];
  expect(values).toHaveLength(3);
  expect(values.every((v) => typeof v === "number" && v > 0)).toBe(true);
  expect(values[2]).toBeLessThan(values[0]); // tracking error falls as KP grows
  await page.getByTestId("study-result").scrollIntoViewIfNeeded();
  await page.waitForTimeout(300);
  await keepScreenshot(page, "study.png");

  // The model changes (another KD): the study's result is marked out of date.
  await expect(page.getByTestId("study-stale")).toHaveCount(0);
  await setField(page, "parameter-value-KD", "0.05");
  await expect(page.getByTestId("study-stale")).toBeVisible();
});

test("a 2-parameter study is drawn as a heat map with its colour scale", async ({ page }) => {
  await page.setViewportSize({ width: 1600, height: 1300 }); // a taller bottom panel: form and map in one view
  await openFresh(page);
  await openLibrary(page, "active_prosthesis");
  await page.getByTestId("tab-study").click();
  await page.getByTestId("study-parameter-0").selectOption("KP");
  await page.getByTestId("study-count-0").fill("5");
  await page.getByTestId("study-add-axis").click();
  await page.getByTestId("study-parameter-1").selectOption("KD");
  await page.getByTestId("study-count-1").fill("4");
  await page.getByTestId("study-measure-kind").selectOption("energy_dissipated");
  await expect(page.getByTestId("study-signal")).toHaveCount(0); // an energy measure needs no signal
  await page.getByTestId("study-measure-kind").selectOption("max_abs_difference");
  await page.getByTestId("study-signal").selectOption("thetaA");
  await page.getByTestId("study-other").selectOption("thetaP");
  await page.getByTestId("study-run").click();
  await expect(page.getByTestId("study-progress")).toHaveAttribute("data-status", "done", { timeout: 60_000 });
  await expect(page.getByTestId("study-progress")).toHaveAttribute("data-done", "20");
  const map = page.getByTestId("study-heatmap");
  await expect(map).toHaveAttribute("data-shape", "5x4");
  const canvas = map.locator("canvas");
  await canvas.scrollIntoViewIfNeeded();
  await expect(canvas).toBeVisible();
  const box = (await canvas.boundingBox())!;
  await page.mouse.move(box.x + 120, box.y + 40);
  await expect(page.getByTestId("study-heatmap-tip")).toContainText(/KP = .*KD = .*: /);
  await page.waitForTimeout(200);
  await keepScreenshot(page, "study-heatmap.png");
});

test("a long study can be cancelled: the bar stops short and what ran is kept", async ({ page }) => {
  await openFresh(page);
  await openLibrary(page, "active_prosthesis");
  await page.getByTestId("tab-study").click();
  await page.getByTestId("study-parameter-0").selectOption("KP");
  await page.getByTestId("study-count-0").fill("40");
  await page.getByTestId("study-add-axis").click();
  await page.getByTestId("study-parameter-1").selectOption("KD");
  await page.getByTestId("study-count-1").fill("25");
  await page.getByTestId("study-measure-kind").selectOption("energy_dissipated");
  await page.getByTestId("study-run").click();
  const bar = page.getByTestId("study-progress");
  await expect(bar).toHaveAttribute("data-total", "1000");
  await expect(page.getByTestId("study-cancel")).toBeEnabled();
  await page.getByTestId("study-cancel").click();
  await expect(bar).toHaveAttribute("data-status", "cancelled", { timeout: 30_000 });
  expect(Number(await bar.getAttribute("data-done"))).toBeLessThan(1000);
  await expect(page.getByTestId("study-heatmap")).toHaveAttribute("data-shape", "40x25");
  await expect(page.getByTestId("study-run")).toBeEnabled();
});
