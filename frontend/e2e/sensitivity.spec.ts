import { expect, test, type Page } from "@playwright/test";
import { editorState, keepScreenshot, openFresh, openLibrary } from "./helpers";

/** Replace the chosen outputs of a picker (sens-outputs, mc-outputs) by one. */
async function chooseOutput(page: Page, picker: string, name: string): Promise<void> {
  const chips = page.getByTestId(picker).getByTestId(`${picker}-chip`);
  while ((await chips.count()) > 0) await chips.first().getByRole("button").click();
  await page.getByTestId(`${picker}-add`).selectOption(name);
  await expect(chips).toHaveCount(1);
  await expect(chips.first()).toHaveAttribute("data-name", name);
}

/** Move a panel's splitter with its arrow keys (16 px a press): the screenshots give the bottom panel room. */
async function moveSplitter(page: Page, panel: string, key: string, presses: number): Promise<void> {
  const splitter = page.getByTestId(`splitter-${panel}`);
  await splitter.focus();
  for (let i = 0; i < presses; i++) await splitter.press(key);
}

test("sensitivities of the string tube's thetaP to RjointA and Ks1, ranked as the API ranks them; a 20-sample Monte Carlo band", async ({ page }) => {
  // A sensitivity of 5 runs and a band of 20 on a shared 2-core machine, with the editor around them.
  test.setTimeout(420_000);
  await page.setViewportSize({ width: 1280, height: 720 });
  await openFresh(page);
  await openLibrary(page, "string_tube_unlike");
  await page.getByTestId("run").click();
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok", { timeout: 60_000 });

  await page.getByTestId("tab-sensitivity").click();
  // Room for the tab: the 3D view folded (software WebGL starves a busy machine; this spec does not need it), a taller bottom panel.
  await page.getByTestId("view3d-toggle").click();
  await expect(page.getByTestId("view3d-frame")).toHaveCount(0);
  await moveSplitter(page, "bottom", "ArrowUp", 15);
  const panel = page.getByTestId("sensitivity-panel");
  await expect(panel).toBeVisible();
  // Every parameter given as a number is offered, and all are chosen at first.
  const names = await editorState<string[]>(page, "(s) => Object.keys(s.doc.parameters).filter((k) => typeof s.doc.parameters[k].value === 'number')");
  const boxes = page.getByTestId("sens-parameter");
  await expect(boxes).toHaveCount(names.length);
  await expect(page.getByTestId("sens-run")).toContainText(`${1 + 2 * names.length} runs`);

  // Two parameters: the active joint's damping and the first string's stiffness.
  await page.getByTestId("sens-none").click();
  await panel.locator('[data-testid="sens-parameter"][data-name="RjointA"]').check();
  await panel.locator('[data-testid="sens-parameter"][data-name="Ks1"]').check();
  await chooseOutput(page, "sens-outputs", "thetaP");
  await expect(page.getByTestId("sens-run")).toContainText("5 runs");
  await page.getByTestId("sens-run").click();
  await expect(page.getByTestId("sens-section")).toHaveAttribute("data-status", "ok", { timeout: 90_000 });

  // The table ranks the joint's damping first: the strings are stiff, so Ks1 hardly moves thetaP.
  const rows = page.getByTestId("sens-row");
  await expect(rows).toHaveCount(2);
  await expect(rows.nth(0)).toHaveAttribute("data-parameter", "RjointA");
  await expect(rows.nth(1)).toHaveAttribute("data-parameter", "Ks1");
  const shown = await rows.evaluateAll((rs) => rs.map((r) => Number(r.getAttribute("data-score"))));
  expect(shown[0]).toBeGreaterThan(100 * shown[1]);

  // The same scores as the API gives for the same document, asked directly.
  const model = await editorState<unknown>(page, "(s) => s.doc");
  const direct = await page.request.post("/api/sensitivity", { data: { model, outputs: ["thetaP"], vary: ["RjointA", "Ks1"] } });
  expect(direct.ok()).toBe(true);
  const answer = (await direct.json()) as { ranking: { thetaP: { parameter: string; score: number }[] } };
  expect(answer.ranking.thetaP.map((r) => r.parameter)).toEqual(["RjointA", "Ks1"]);
  answer.ranking.thetaP.forEach((r, i) => expect(shown[i]).toBeCloseTo(r.score, 12));

  // One curve per parameter; a row highlights its curve, again un-highlights it.
  const chart = page.getByTestId("sens-chart");
  await expect(chart).toHaveAttribute("data-curves", "2");
  await expect(chart.locator("canvas")).toBeVisible();
  await expect(chart.locator(".u-legend")).toContainText("RjointA");
  await rows.nth(0).click();
  await expect(chart).toHaveAttribute("data-highlighted", "RjointA");
  await expect(rows.nth(0)).toHaveAttribute("aria-selected", "true");
  await page.getByTestId("sens-run").evaluate((e) => e.parentElement!.scrollIntoView({ block: "start" }));
  await page.waitForTimeout(300);
  await keepScreenshot(page, "sensitivity.png");
  await page.setViewportSize({ width: 1024, height: 768 });
  await page.waitForTimeout(300);
  await page.screenshot({ path: "test-results-f/screens/sensitivity-1024.png" });
  await page.setViewportSize({ width: 1280, height: 720 });
  await rows.nth(0).press("Enter");
  await expect(chart).toHaveAttribute("data-highlighted", "");

  // Monte Carlo: RjointA normal ± 50 %, 20 samples, the band of thetaP.
  const mc = page.getByTestId("mc-section");
  await mc.scrollIntoViewIfNeeded();
  await page.getByTestId("mc-add").selectOption("RjointA");
  await expect(page.getByTestId("mc-distribution")).toHaveAttribute("data-parameter", "RjointA");
  await page.getByTestId("mc-percent-0").fill("50");
  await page.getByTestId("mc-samples").fill("20");
  await chooseOutput(page, "mc-outputs", "thetaP");
  await expect(page.getByTestId("mc-start")).toContainText("20 runs");
  await page.getByTestId("mc-start").click();
  const progress = page.getByTestId("mc-progress");
  await expect(progress).toHaveAttribute("data-status", "done", { timeout: 120_000 });
  await expect(progress).toHaveAttribute("data-done", "20");
  await expect(progress).toHaveAttribute("data-total", "20");
  await expect(page.getByTestId("mc-result")).toHaveAttribute("data-runs", "20");
  await expect(page.getByTestId("mc-summary")).toContainText("20 runs in the band, none failed");

  // The band is drawn: uPlot built the fill between the 95 % and 5 % series; the legend lists them, the mean and the nominal run.
  const band = page.getByTestId("mc-chart");
  await expect(band).toHaveAttribute("data-band-drawn", "1");
  await expect(band).toHaveAttribute("data-nominal", "1");
  const legend = band.locator(".u-legend");
  for (const label of ["5–95 % band", "5 %", "mean", "nominal"]) await expect(legend).toContainText(label);
  await page.getByTestId("mc-start").evaluate((e) => e.parentElement!.scrollIntoView({ block: "start" }));
  await page.waitForTimeout(300);
  await keepScreenshot(page, "montecarlo.png");
  await page.setViewportSize({ width: 1024, height: 768 });
  await page.waitForTimeout(300);
  await page.screenshot({ path: "test-results-f/screens/montecarlo-1024.png" });
});
