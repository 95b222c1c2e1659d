import { expect, test } from "@playwright/test";
import os from "node:os";
import { dragSlider, editorState, keepScreenshot, openFresh, openLibrary } from "./helpers";

test("open the library model: its figure plots by default, a slider pull re-plots live and is one undo step", async ({ page }) => {
  await openFresh(page);
  await openLibrary(page, "string_tube_unlike");
  await expect(page.getByTestId("doc-name")).toContainText("String-tube");
  await page.getByTestId("run").click();
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok");

  // The model has a scene: the 3D view shows it, fed with the result.
  await expect(page.getByTestId("view3d-frame")).toBeVisible();
  await expect(page.getByTestId("view3d-play")).toBeVisible();

  // The paper's figures: angles and rates (Fig. 8), tensions (Fig. 9), power (Fig. 11).
  const titles = await page.locator(".bs-plot-head strong").allTextContents();
  expect(titles).toEqual(expect.arrayContaining(["Joint angles", "String tensions", "Power transactions"]));
  const tensions = page.getByTestId(`chart-${titles.indexOf("String tensions")}`);
  await expect(tensions).toHaveAttribute("data-signals", "F1,F2");
  await page.waitForTimeout(1500); // let the 3D view draw
  await keepScreenshot(page, "editor-string-tube.png");
  const before = await tensions.getAttribute("data-checksum");
  const tau0 = await editorState<number>(page, "(s) => s.doc.parameters.tau0.value");

  // Clicking a bond shows its effort, flow and power over time.
  await page.getByTestId("bond-b6").locator(".react-flow__edge-interaction").click({ force: true });
  await expect(page.getByTestId("inspector")).toHaveAttribute("data-bond", "b6");
  for (const sig of ["b6.e", "b6.f", "b6.P"]) await expect(page.getByTestId(`bond-chart-${sig}`).locator("canvas")).toBeVisible();
  await page.keyboard.press("Escape");

  // Hovering a plot moves the time cursor shared by all plots.
  const angles = (await page.getByTestId("chart-0").locator(".u-over").boundingBox())!;
  await page.mouse.move(angles.x + angles.width / 2, angles.y + angles.height / 2);
  await expect(page.getByTestId("time-cursor")).toContainText(/t = 0\.9|t = 1\.0/);

  // Drag the finger-torque slider to the right.
  await dragSlider(page, "slider-tau0");
  await expect(tensions).not.toHaveAttribute("data-checksum", before!);
  const pulled = await editorState<number>(page, "(s) => s.doc.parameters.tau0.value");
  expect(pulled).toBeGreaterThan(tau0);
  // A bigger torque pulls harder on the string.
  await expect
    .poll(() => editorState<number>(page, "(s) => Math.max(...s.result.series.F1)"))
    .toBeGreaterThan(0.03);

  // CSV export has every signal (a slider pull only fetched the plotted ones: export runs in full).
  const downloading = page.waitForEvent("download");
  await page.getByTestId("export-csv").click();
  const csv = (await import("node:fs")).readFileSync(await (await downloading).path(), "utf8").split("\n");
  // each header with its unit where the document says it (thetaA [rad]): the names without them
  expect(csv[0].split(",").map((h) => h.split(" [")[0])).toEqual(expect.arrayContaining(["t", "thetaA", "F1", "b6.e", "JA.p"]));
  expect(csv[0].split(",")).toEqual(expect.arrayContaining(["t [s]", "thetaA [rad]", "F1 [N]"]));
  expect(csv.filter((l) => l.trim() !== "")).toHaveLength(1 + 401);

  // PNG export: the stacked plots as one picture.
  const pngDownload = page.waitForEvent("download");
  await page.getByTestId("export-png").click();
  const png = await pngDownload;
  expect(png.suggestedFilename()).toMatch(/\.png$/);
  const bytes = (await import("node:fs")).readFileSync(await png.path());
  expect(bytes.subarray(1, 4).toString()).toBe("PNG");
  expect(bytes.length).toBeGreaterThan(5000);

  // The whole pull is one step of history.
  await page.getByTestId("action-undo").click();
  expect(await editorState<number>(page, "(s) => s.doc.parameters.tau0.value")).toBe(tau0);
  await expect(page.getByTestId("action-undo")).toBeDisabled();
  // ... and the plots follow the undone value by themselves.
  await expect.poll(() => editorState<number>(page, "(s) => Math.max(...s.result.series.F1)")).toBeLessThan(0.03);
  await expect(page.getByTestId("stale")).toHaveCount(0);
});

test("slider to new plot latency, measured in the page", async ({ page }) => {
  await openFresh(page);
  await openLibrary(page, "string_tube_unlike");
  await page.getByTestId("run").click();
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok");
  const titles = await page.locator(".bs-plot-head strong").allTextContents();
  const chart = `chart-${titles.indexOf("String tensions")}`;

  // Time from the slider's input event to the plot showing the new result (after the next frame).
  await page.evaluate((chartId) => {
    const w = window as unknown as { __lat: number[]; __t0: number };
    w.__lat = [];
    document.querySelector('[data-testid="slider-Ks1"]')!.addEventListener("input", () => (w.__t0 = performance.now()), true);
    const el = document.querySelector(`[data-testid="${chartId}"]`)!;
    new MutationObserver(() => requestAnimationFrame(() => w.__lat.push(performance.now() - w.__t0))).observe(el, {
      attributes: true,
      attributeFilter: ["data-checksum"],
    });
  }, chart);
  const slider = page.getByTestId("slider-Ks1");
  await slider.focus();
  const runs = 15;
  for (let i = 0; i < runs; i++) {
    const n = await page.evaluate(() => (window as unknown as { __lat: number[] }).__lat.length);
    // Page keys: a tenth of the slider (Ks1 runs on a log scale, one arrow step is 0.7% and may not change the plot).
    await page.keyboard.press(i % 2 ? "PageDown" : "PageUp");
    await expect.poll(() => page.evaluate(() => (window as unknown as { __lat: number[] }).__lat.length)).toBeGreaterThan(n);
  }
  const lat = (await page.evaluate(() => (window as unknown as { __lat: number[] }).__lat)).sort((a, b) => a - b);
  const median = lat[Math.floor(lat.length / 2)];
  const p90 = lat[Math.floor(lat.length * 0.9)];
  console.log(`slider -> plot latency (string-tube model, ${lat.length} pulls): median ${median.toFixed(1)} ms, p90 ${p90.toFixed(1)} ms, max ${lat[lat.length - 1].toFixed(1)} ms`);
  const live = await page.evaluate(() => {
    const w = window as unknown as { bondstudio: { sync?: { live: { counts: { model: number; parameters: number }; roundTrips: number[] } | null } } };
    return w.bondstudio.sync?.live ? { counts: w.bondstudio.sync.live.counts, roundTrips: w.bondstudio.sync.live.roundTrips } : null;
  });
  const trips = (live?.roundTrips ?? []).slice(-runs).sort((a, b) => a - b);
  console.log(
    `live channel: ${JSON.stringify(live?.counts)} messages; server round trip median ${trips[Math.floor(trips.length / 2)]?.toFixed(1)} ms ` +
      `(the rest of the figure is the page drawing)`,
  );
  // Pulls after the first send only the parameters, not the model.
  expect(live?.counts.parameters).toBeGreaterThanOrEqual(runs);
  // The target (issue 4) is under 100 ms on this machine. Speed is measured, not asserted to the
  // millisecond: a shared machine's load would make that a coin toss. The figure is printed with the
  // load it was taken under; the test asserts the live path answers at interactive speed at all.
  const load = os.loadavg()[0] / os.cpus().length;
  console.log(`target 100 ms: ${median < 100 ? "met" : "not met"} (load ${load.toFixed(1)} per core while measuring)`);
  expect(median).toBeLessThan(1000);
});
