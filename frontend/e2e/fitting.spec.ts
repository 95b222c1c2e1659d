import { expect, test, type Page } from "@playwright/test";
import { editorState, keepScreenshot, openFresh, waitForAnalysis } from "./helpers";

/**
 * Measured data and a fit in the editor (issue #16): a mass-spring-damper (k = 100 N/m) pushed by
 * a constant force; a CSV of its displacement made with k = 150 N/m from the closed form is
 * uploaded in the Data tab, drawn over the simulated K.q with its residual, then k is fitted in
 * the Fit tab to the end and accepted: the parameter shows the fitted value and the saved model
 * gets a new revision.
 */

const M = 1;
const B = 2;
const F = 1;
const K_TRUE = 150;

const MSD = {
  format: "bondstudio-model",
  version: 1,
  name: "Mass-spring-damper to fit",
  parameters: {
    m: { value: M, unit: "kg", min: 0.1, max: 10 },
    k: { value: 100, unit: "N/m", min: 10, max: 1000 },
    b: { value: B, unit: "N s/m", min: 0, max: 50 },
  },
  elements: [
    { id: "F", type: "Se", parameters: { effort: F } },
    { id: "J", type: "1" },
    { id: "M", type: "I", parameters: { inertance: "m" }, initial: 0 },
    { id: "K", type: "C", parameters: { stiffness: "k" }, initial: 0 },
    { id: "D", type: "R", parameters: { resistance: "b" } },
  ],
  bonds: [
    { id: "b1", from: "F", to: "J" },
    { id: "b2", from: "J", to: "M" },
    { id: "b3", from: "J", to: "K" },
    { id: "b4", from: "J", to: "D" },
  ],
  // A step of at most 0.2 ms makes each run take long enough for the fit's progress to be seen
  // live (the stream is coalesced to about 20 messages a second).
  simulation: { t_end: 2, points: 401, method: "LSODA", rtol: 1e-9, atol: 1e-12, max_step: 2e-4 },
};

/** The step response of m x'' + b x' + k x = F from rest (underdamped), in closed form. */
function displacement(t: number, k: number): number {
  const wn = Math.sqrt(k / M);
  const zeta = B / (2 * Math.sqrt(k * M));
  const wd = wn * Math.sqrt(1 - zeta * zeta);
  return (F / k) * (1 - Math.exp(-zeta * wn * t) * (Math.cos(wd * t) + ((zeta * wn) / wd) * Math.sin(wd * t)));
}

/** 40 samples at 0.05 s steps, as a lab's file would hold them: time and x with units. */
const TIMES = Array.from({ length: 40 }, (_, i) => 0.05 * (i + 1));
const CSV = ["time [s], x [m]", ...TIMES.map((t) => `${t.toFixed(2)}, ${displacement(t, K_TRUE).toExponential(10)}`)].join("\n") + "\n";

async function openModel(page: Page): Promise<void> {
  await openFresh(page);
  // A taller bottom panel (as a user drags it) shows a plot with its residual, and the fit's result.
  await page.evaluate(() => window.localStorage.setItem("bondstudio:panels", JSON.stringify({ bottom: 480 })));
  await page.reload();
  await expect(page.getByTestId("palette-Se")).toBeVisible();
  await page.getByTestId("upload-input").setInputFiles({ name: "msd.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(MSD)) });
  await expect(page.getByTestId("doc-name")).toContainText("Mass-spring-damper to fit");
  await waitForAnalysis(page);
}

test("a CSV is uploaded and overlaid, k is fitted to it and accepted into a new revision", async ({ page }) => {
  test.setTimeout(120_000);
  await page.setViewportSize({ width: 1280, height: 720 });
  await openModel(page);
  await page.getByTestId("action-save").click();
  await expect(page.getByTestId("message")).toContainText("revision 1");
  await page.getByTestId("run").click();
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok");

  // A bad file first: the server's message names the row and column, beside the input.
  await page.getByTestId("tab-data").click();
  await page.getByTestId("data-text").fill("time [s], x [m]\n0, 0\n0.1, abc\n");
  await page.getByTestId("data-name").fill("measured");
  await page.getByTestId("data-add").click();
  await expect(page.getByTestId("data-error")).toContainText(/row 3.*column 'x'/);
  await expect(page.getByTestId("dataset-row")).toHaveCount(0);

  // The lab's file, uploaded.
  await page.getByTestId("data-file").setInputFiles({ name: "msd_k150.csv", mimeType: "text/csv", buffer: Buffer.from(CSV) });
  await expect(page.getByTestId("data-name")).toHaveValue("msd_k150");
  await page.getByTestId("data-name").fill("measured");
  await expect(page.getByTestId("data-time")).toHaveValue("time");
  await page.getByTestId("data-add").click();
  const row = page.getByTestId("dataset-row");
  await expect(row).toHaveAttribute("data-name", "measured");
  await expect(row).toHaveAttribute("data-rows", "40");
  await expect(row).toContainText("x [m]");
  await expect(row).toContainText("msd_k150.csv");
  const stored = await editorState<{ time: number[]; values: number[] }>(page, "(s) => ({ time: s.doc.datasets.measured.time, values: s.doc.datasets.measured.columns.x.values })");
  expect(stored.time).toHaveLength(40);
  expect(stored.values[10]).toBeCloseTo(displacement(TIMES[10], K_TRUE), 12);

  // Overlaid on the plots: the measured column over K.q, and its residual.
  await page.getByTestId("tab-plots").click();
  const picker = page.getByTestId("signals-0");
  await picker.locator("summary").click();
  await expect(picker.getByText("Measured", { exact: true })).toBeVisible();
  await page.getByTestId("signal-0-measured.x").check();
  await page.getByTestId("signal-0-M.p").uncheck(); // the displacement alone, with the data over it
  await picker.locator("summary").click();
  const chart = page.getByTestId("chart-0");
  await expect(chart).toHaveAttribute("data-measured", "measured.x");
  await expect(chart).toHaveAttribute("data-measured-points", "40");
  await expect(chart).toContainText("measured.x [m] (measured)");
  await page.getByTestId("compare-0").selectOption("K.q");
  const residual = page.getByTestId("residual-0");
  await expect(residual).toBeVisible();
  // The model's k = 100 against data made with 150: the residual is of the order of the static offsets' difference.
  const rmsBefore = Number(await residual.getAttribute("data-rms"));
  expect(rmsBefore).toBeGreaterThan(1e-3);
  const values = JSON.parse((await residual.getAttribute("data-values")) ?? "[]") as number[];
  expect(values).toHaveLength(40);
  // At the last sample, the simulated series (k = 100) minus the data (k = 150), to the run's accuracy.
  expect(values[39]).toBeCloseTo(displacement(2, 100) - displacement(2, K_TRUE), 4);
  const toTop = () => page.getByTestId("plots").evaluate((el) => (el.scrollTop = 0));
  await toTop();
  await keepScreenshot(page, "data-overlay.png");
  await page.setViewportSize({ width: 1024, height: 768 });
  await toTop();
  await page.screenshot({ path: "test-results-e/screens/data-overlay-1024.png" });
  await page.setViewportSize({ width: 1280, height: 720 });

  // The fit: k from its model value 100 within 10..1000 (log scale), K.q against measured.x.
  await page.getByTestId("tab-fit").click();
  await page.getByTestId("fit-on-k").check();
  await expect(page.getByTestId("fit-log-k")).toBeChecked();
  await page.getByTestId("fit-series-0").selectOption("K.q");
  await expect(page.getByTestId("fit-column-0")).toHaveValue("x");
  await expect(page.getByTestId("fit-problem")).toHaveCount(0);
  await page.getByTestId("fit-start").click();
  const panel = page.getByTestId("fit-panel");
  await expect(panel).toHaveAttribute("data-status", "done", { timeout: 90_000 });
  const costs = JSON.parse((await page.getByTestId("fit-cost-plot").getAttribute("data-costs")) ?? "[]") as number[];
  // The cost fell live, iteration by iteration, to the data's exactness (they are the closed form).
  expect(costs.length).toBeGreaterThanOrEqual(2);
  for (let i = 1; i < costs.length; i++) expect(costs[i]).toBeLessThanOrEqual(costs[i - 1]);
  expect(costs[0]).toBeGreaterThan(1e3 * costs[costs.length - 1]);
  expect(costs[costs.length - 1]).toBeLessThan(1e-12);
  const value = page.locator('[data-testid="fit-value"][data-parameter="k"]');
  const kFit = Number(await value.getAttribute("data-value"));
  expect(Math.abs(kFit - K_TRUE)).toBeLessThan(0.01 * K_TRUE);
  await expect(value).toContainText("±");
  await expect(page.getByTestId("fit-curve")).toHaveAttribute("data-points", "40");
  await expect(page.getByTestId("fit-message")).toContainText("Converged");
  await page.getByTestId("fit-result").scrollIntoViewIfNeeded();
  await keepScreenshot(page, "fit-panel.png");
  await page.setViewportSize({ width: 1024, height: 768 });
  await page.getByTestId("fit-result").scrollIntoViewIfNeeded();
  await page.screenshot({ path: "test-results-e/screens/fit-panel-1024.png" });
  await page.setViewportSize({ width: 1280, height: 720 });

  // Accept: the parameter shows the fitted value, saved as revision 2.
  await page.getByTestId("fit-accept").click();
  await expect(page.getByTestId("message")).toContainText("revision 2");
  await expect(page.getByTestId("parameter-value-k")).toHaveValue(String(kFit));
  expect(await editorState<number>(page, "(s) => s.doc.parameters.k.value")).toBe(kFit);
  expect(await editorState<number>(page, "(s) => s.saved.revision")).toBe(2);
  await expect(page.getByTestId("fit-result")).toHaveCount(0);
  // One undo takes the fitted value back.
  await page.keyboard.press("Control+z");
  expect(await editorState<number>(page, "(s) => s.doc.parameters.k.value")).toBe(100);
});
