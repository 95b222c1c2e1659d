import { expect, test, type Page } from "@playwright/test";
import { openFresh, waitForAnalysis } from "./helpers";

/**
 * The bar under the editor's plots at laptop widths (issue #15): with a run's point count, its
 * time and its switching events in it, one line cut them at 1024 px ("2501 poin… 6 sw…") and at
 * 1280 px. On a plots panel under 1000 px wide (both of those) the bar takes a second line for
 * the status, so every part of it is whole and inside the bar; at 1920 px it fits one line. The
 * model: a ball bouncing on a stiff floor (six switches, as in events.spec.ts).
 */

const BALL = {
  format: "bondstudio-model",
  version: 1,
  name: "Bouncing ball",
  parameters: { m: { value: 1 }, g0: { value: 9.81 }, k: { value: 1e5 }, c: { value: 20 }, h0: { value: 1 } },
  elements: [
    { id: "gravity", type: "Se", parameters: { effort: "-m*g0" } },
    { id: "J", type: "1" },
    { id: "ball", type: "I", parameters: { inertance: "m" }, initial: 0 },
    { id: "floor", type: "C", parameters: { effort_law: "where(q < 0, k*q + c*f, 0)" }, initial: "h0" },
  ],
  bonds: [
    { id: "b1", from: "gravity", to: "J" },
    { id: "b2", from: "J", to: "ball" },
    { id: "b3", from: "J", to: "floor" },
  ],
  plots: [{ title: "Height of the ball", signals: ["floor.q"] }],
  simulation: { t_end: 2.5, points: 2501 },
};

/** Each part of the bar: its text, whether it is cut (its text wider than its box) and whether it lies inside the bar. */
async function barParts(page: Page) {
  return page.getByTestId("plots").locator(".bs-plots-bar").evaluate((bar) => {
    const outer = bar.getBoundingClientRect();
    return [...bar.children].map((el) => {
      const r = el.getBoundingClientRect();
      return {
        text: (el.textContent ?? "").trim(),
        cut: el.scrollWidth > el.clientWidth + 1,
        inside: r.left >= outer.left - 1 && r.right <= outer.right + 1 && r.top >= outer.top - 1 && r.bottom <= outer.bottom + 1,
        middle: (r.top + r.bottom) / 2,
      };
    });
  });
}

for (const [width, height, lines] of [
  [1024, 768, 2],
  [1280, 720, 2],
  [1920, 1080, 1],
] as const) {
  test(`at ${width}x${height} the plots' bar shows its status whole (${lines} line${lines > 1 ? "s" : ""})`, async ({ page }) => {
    await page.setViewportSize({ width, height });
    await openFresh(page);
    await page.getByTestId("upload-input").setInputFiles({ name: "model.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(BALL)) });
    await expect(page.getByTestId("doc-name")).toContainText("Bouncing ball");
    await waitForAnalysis(page);
    await page.getByTestId("run").click();
    await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok");
    await expect(page.getByTestId("event-count")).toHaveText("6 switching events");
    await expect(page.getByTestId("simulation-status")).toContainText("2501 points");

    // The cursor's time in the bar too: the longest the bar gets.
    const plot = page.getByTestId("chart-0").locator(".u-over");
    const box = (await plot.boundingBox())!;
    const barBefore = (await page.getByTestId("plots").locator(".bs-plots-bar").boundingBox())!;
    await page.mouse.move(box.x + box.width * 0.4, box.y + box.height / 2);
    await expect(page.getByTestId("time-cursor")).toBeVisible();
    const parts = await barParts(page);
    const shown = parts.filter((p) => p.text !== "");
    expect(shown.map((p) => p.text)).toEqual(expect.arrayContaining(["6 switching events", "+ Plot", "CSV", "PNG"]));
    for (const p of shown) {
      expect(p.cut, `${p.text} is cut`).toBe(false);
      expect(p.inside, `${p.text} is outside the bar`).toBe(true);
    }
    // its lines: the parts' middles, those within 8 px of each other on one line
    const middles = shown.map((p) => p.middle).sort((a, b) => a - b);
    expect(middles.filter((m, i) => i === 0 || m - middles[i - 1] > 8).length).toBe(lines);
    // the cursor's time coming did not change the bar's height (the plots do not move under the mouse)
    const barAfter = (await page.getByTestId("plots").locator(".bs-plots-bar").boundingBox())!;
    expect(barAfter.height).toBeCloseTo(barBefore.height, 0);
    await page.screenshot({ path: `test-results-b/plots-bar-${width}x${height}.png` });
  });
}
