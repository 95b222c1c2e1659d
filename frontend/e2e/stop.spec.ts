import { expect, test } from "@playwright/test";
import { openFresh, openLibrary, waitForAnalysis } from "./helpers";

/**
 * The Stop button (issue #15): a run that would take minutes (a microsecond step over 100 s) is
 * stopped from the editor and shows what it computed, marked partial; a long study is stopped by
 * the same button beside Run and keeps the points that ran.
 */

/** A driven mass-spring-damper whose run takes minutes: 10^8 steps of at most a microsecond. */
const LONG_RUN = {
  format: "bondstudio-model",
  version: 1,
  name: "Long run",
  parameters: {
    m: { value: 1.0, unit: "kg", min: 0.1, max: 10 },
    k: { value: 100.0, unit: "N/m", min: 1, max: 1000 },
    b: { value: 2.0, unit: "N s/m", min: 0, max: 50 },
  },
  elements: [
    { id: "F", type: "Se", parameters: { effort: "sin(10*t)" } },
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
  simulation: { t_end: 100, points: 20001, method: "LSODA", max_step: 1e-6 },
};

test("a long run is stopped with the Stop button: the status says where, the plot shows the partial series", async ({ page }) => {
  await openFresh(page);
  await page.getByTestId("upload-input").setInputFiles({ name: "long.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(LONG_RUN)) });
  await expect(page.getByTestId("doc-name")).toContainText("Long run");
  await waitForAnalysis(page);
  await expect(page.getByTestId("run-stop")).toHaveCount(0); // nothing in flight: no Stop

  await page.getByTestId("run").click();
  const stop = page.getByTestId("run-stop");
  await expect(stop).toBeEnabled();
  await expect(page.getByTestId("simulation-status")).toHaveText("Simulating…");
  await page.waitForTimeout(1500); // some steps computed
  // Keyboard reachable: from Run, Tab reaches Stop and Enter presses it.
  await page.getByTestId("run").focus();
  await page.keyboard.press("Tab");
  await expect(stop).toBeFocused();
  await page.keyboard.press("Enter");

  const status = page.getByTestId("simulation-status");
  await expect(status).toContainText(/^Stopped at t = [0-9.e-]+ s \(partial result\)/, { timeout: 5_000 });
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok");
  await expect(stop).toHaveCount(0);
  const at = Number(await status.getAttribute("data-stopped-at"));
  expect(at).toBeGreaterThan(0);
  expect(at).toBeLessThan(100);
  const points = Number((await status.textContent())!.match(/· (\d+) points/)![1]);
  expect(points).toBeGreaterThanOrEqual(1);
  expect(points).toBeLessThan(20001);
  // The plot draws what was computed.
  await expect(page.getByTestId("chart-0").locator("canvas").first()).toBeVisible();
  const shown = await page.evaluate(() => {
    const s = (window as unknown as { bondstudio: { store: { getState(): { result: { t: number[]; stoppedAt?: number } | null } } } }).bondstudio.store.getState();
    return { n: s.result?.t.length ?? 0, last: s.result?.t.at(-1) ?? -1, stoppedAt: s.result?.stoppedAt };
  });
  expect(shown.n).toBe(points);
  expect(shown.stoppedAt).toBe(at);
  expect(shown.last).toBeLessThanOrEqual(at);
  await expect(page.getByTestId("run")).toBeEnabled();
});

test("a long study is stopped by the Stop beside Run and keeps the points that ran", async ({ page }) => {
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
  await expect(bar).toHaveAttribute("data-status", "running");
  // The study runs on while the plots are shown; the Stop beside Run stops it.
  await page.getByTestId("tab-plots").click();
  await page.getByTestId("run-stop").click();
  await page.getByTestId("tab-study").click();
  await expect(bar).toHaveAttribute("data-status", "cancelled", { timeout: 30_000 });
  expect(Number(await bar.getAttribute("data-done"))).toBeLessThan(1000);
  await expect(page.getByTestId("study-heatmap")).toHaveAttribute("data-shape", "40x25");
  await page.getByTestId("tab-plots").click();
  await expect(page.getByTestId("run-stop")).toHaveCount(0);
});
