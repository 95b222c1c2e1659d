import { expect, test } from "@playwright/test";
import { keepScreenshot, openFresh, openLibrary } from "./helpers";

/**
 * The Frequency tab (issue #14) on the pretensioned string tube: the Bode plot and the modes
 * table come from POST /api/linearize, a slider pull moves the string mode, and a mode's row
 * lights its storage elements on the graph.
 */
test("the string tube's Bode plot and modes follow the stiffness slider; a mode lights its storage elements", async ({ page }) => {
  test.setTimeout(180_000); // the 3D view starts beside it: slow on a loaded machine
  await openFresh(page);
  await openLibrary(page, "string_tube_unlike_pretensioned");
  await page.getByTestId("tab-frequency").click();
  const panel = page.getByTestId("frequency-panel");
  await expect(panel).toHaveAttribute("data-status", "ok", { timeout: 60_000 });
  await expect(page.getByTestId("freq-input")).toHaveValue("tauA");
  await expect(page.getByTestId("freq-bode").locator("canvas")).toHaveCount(2);
  expect(Number(await page.getByTestId("freq-bode").getAttribute("data-points"))).toBeGreaterThan(10);
  expect(Number(await page.getByTestId("freq-magnitude").getAttribute("data-values"))).toBeGreaterThan(10);
  await expect(page.getByTestId("freq-pz").locator('[data-testid="freq-pole"]')).not.toHaveCount(0);

  // The string mode: the fastest one, f = |lambda| / 2 pi.
  const rows = page.getByTestId("freq-modes").locator("tbody tr");
  await expect(rows).not.toHaveCount(0);
  const fastest = async () => Math.max(...(await rows.evaluateAll((trs) => trs.map((tr) => Number((tr as HTMLElement).dataset.frequencyHz)))));
  const before = await fastest();
  expect(before).toBeGreaterThan(1);

  // A pull of the string stiffness moves it (stiffer strings: a faster mode).
  const seq = Number(await panel.getAttribute("data-seq"));
  const slider = page.getByTestId("slider-Ks1");
  await slider.scrollIntoViewIfNeeded();
  await slider.focus();
  await page.keyboard.press("PageUp");
  await page.keyboard.press("PageUp");
  await expect.poll(async () => Number(await panel.getAttribute("data-seq")), { timeout: 60_000 }).toBeGreaterThan(seq);
  await expect(panel).toHaveAttribute("data-status", "ok", { timeout: 60_000 });
  await expect.poll(fastest, { timeout: 60_000 }).not.toBeCloseTo(before, 3);
  expect(await fastest()).toBeGreaterThan(before);

  // The string mode's row lights the strings' compliances on the graph.
  const stringRow = rows.filter({ hasText: "Ks1.q" }).last();
  await stringRow.click();
  await expect(stringRow).toHaveAttribute("aria-selected", "true");
  const lit = (await stringRow.getAttribute("data-elements"))!.split(",");
  expect(lit).toContain("Ks1");
  for (const id of lit) await expect(page.getByTestId(`element-${id}`)).toHaveAttribute("data-highlight", "true");
  await expect(page.getByTestId("element-tauA")).not.toHaveAttribute("data-highlight", "true");
  // Clicked again: nothing lit.
  await stringRow.click();
  await expect(page.locator('[data-highlight="true"]')).toHaveCount(0);
});

test("the Frequency tab at 1280x720 (screenshot for the README)", async ({ page }) => {
  test.setTimeout(180_000);
  await page.setViewportSize({ width: 1280, height: 720 });
  // A taller bottom panel and narrower side panels, as a user would drag them for this tab.
  await page.goto("/");
  await page.evaluate(() => {
    window.localStorage.clear();
    window.localStorage.setItem("bondstudio:panels", JSON.stringify({ palette: 186, side: 290, bottom: 490, view3d: 230 }));
  });
  await page.goto("/");
  await openLibrary(page, "string_tube_unlike_pretensioned");
  await page.getByTestId("tab-frequency").click();
  await expect(page.getByTestId("frequency-panel")).toHaveAttribute("data-status", "ok", { timeout: 60_000 });
  const rows = page.getByTestId("freq-modes").locator("tbody tr");
  await rows.filter({ hasText: "Ks1.q" }).last().click();
  await page.getByTestId("frequency-panel").evaluate((el) => (el.scrollTop = 0)); // the click scrolled the row into view
  const mag = (await page.getByTestId("freq-magnitude").locator(".u-over").boundingBox())!;
  await page.mouse.move(mag.x + mag.width * 0.8, mag.y + mag.height / 2);
  await expect(page.getByTestId("freq-readout")).toContainText("Hz");
  await keepScreenshot(page, "frequency-string-tube.png");
});
