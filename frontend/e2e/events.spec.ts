import { expect, test, type Page } from "@playwright/test";
import { openFresh, waitForAnalysis } from "./helpers";

/**
 * Where a run switched, on the editor's plots (issue #15). A ball dropped from h0 = 1 m onto a
 * stiff floor (a C whose law is where(q < 0, k*q + c*f, 0)) touches it and leaves it three
 * times in 2.5 s: six switches, each a tick at the top of the plot of floor.q at its time, the
 * first at the free fall's sqrt(2 h0 / g0); the status line counts them. A mass under Coulomb
 * friction (Fc*sign(f)) driven by F0 sin(w t) sticks: its stuck intervals are bands, and the
 * run's "sliding" notes are listed as the analysis's warnings are, naming the friction element.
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
  plots: [
    { title: "Height of the ball", signals: ["floor.q"] },
    { title: "Momentum", signals: ["ball.p"] },
  ],
  simulation: { t_end: 2.5, points: 2501 },
};

const STICK_SLIP = {
  format: "bondstudio-model",
  version: 1,
  name: "Stick-slip",
  parameters: { m: { value: 1 }, Fc: { value: 1 }, F0: { value: 1.5 }, w: { value: 2 } },
  elements: [
    { id: "drive", type: "Se", parameters: { effort: "F0*sin(w*t)" } },
    { id: "J", type: "1" },
    { id: "mass", type: "I", parameters: { inertance: "m" }, initial: 0 },
    { id: "friction", type: "R", parameters: { effort_law: "Fc*sign(f)" } },
  ],
  bonds: [
    { id: "b1", from: "drive", to: "J" },
    { id: "b2", from: "J", to: "mass" },
    { id: "b3", from: "J", to: "friction" },
  ],
  plots: [{ title: "Velocity", signals: ["b2.f"] }],
  simulation: { t_end: 10, points: 1001 },
};

async function uploadAndRun(page: Page, model: object, name: string): Promise<void> {
  await page.getByTestId("upload-input").setInputFiles({ name: "model.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(model)) });
  await expect(page.getByTestId("doc-name")).toContainText(name);
  await waitForAnalysis(page);
  await page.getByTestId("run").click();
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok");
}

test("the bouncing ball's six switches are ticks on the plot of floor.q at their times, counted in the status", async ({ page }) => {
  await page.setViewportSize({ width: 1280, height: 720 });
  await openFresh(page);
  await uploadAndRun(page, BALL, "Bouncing ball");

  const chart = page.getByTestId("chart-0");
  await expect(chart).toHaveAttribute("data-signals", "floor.q");
  const marks = chart.getByTestId("event-mark");
  await expect(marks).toHaveCount(6);
  await expect(page.getByTestId("event-count")).toHaveText("6 switching events");
  await expect(page.getByTestId("simulation-status")).toContainText("2501 points");

  // Each tick at its time's place along the plot area (t / t_end of its width), in touch-leave pairs.
  const placed = await chart.getByTestId("event-marks").evaluate((el) => {
    const svg = el.querySelector("svg")!;
    return [...el.querySelectorAll("[data-testid=event-mark]")].map((g) => ({ t: Number(g.getAttribute("data-t")), x: Number(g.querySelector("line")!.getAttribute("x1")), width: svg.clientWidth, label: g.getAttribute("aria-label") }));
  });
  expect(placed[0].width).toBeGreaterThan(300);
  for (const m of placed) expect(m.x).toBeCloseTo((m.t / 2.5) * m.width, 6);
  // The first touch: the end of a free fall from h0, sqrt(2 h0 / g0); each contact lasts about
  // half a period of the floor's spring, pi sqrt(m / k) = 9.9 ms.
  expect(placed[0].t).toBeCloseTo(Math.sqrt(2 / 9.81), 4);
  for (const i of [0, 2, 4]) expect(placed[i + 1].t - placed[i].t).toBeCloseTo(Math.PI * Math.sqrt(1 / 1e5), 3);
  expect(placed.map((m) => m.label!.endsWith("→ true"))).toEqual([true, false, true, false, true, false]);

  // The second plot (ball.p) has the same ticks; the tooltip says when, whose law and which way.
  await expect(page.getByTestId("chart-1").getByTestId("event-mark")).toHaveCount(6);
  // The pointer on the first tick (the top strip finds the nearest: the second is 2 px away).
  await chart.evaluate((el) => {
    for (let up: Element | null = el; up; up = up.parentElement) up.scrollTop = 0; // the plot's title in view, under the bar
  });
  const box = (await marks.first().locator("line").boundingBox())!;
  await page.mouse.move(box.x + box.width / 2, box.y + 4);
  const tip = chart.getByTestId("event-tip");
  await expect(tip).toHaveText("t = 0.4515 s · floor: floor.q < 0 → true");
  // The chart's own cursor still follows the mouse under the marks (its legend shows a time).
  await expect(page.getByTestId("time-cursor")).toContainText(/t = 0\.45\d* s/);
  await page.screenshot({ path: "test-results-events/events-bouncing-ball.png" });

  // From the keyboard: a mark takes the focus and shows its tooltip.
  await marks.nth(1).focus();
  await expect(tip).toHaveText("t = 0.4615 s · floor: floor.q < 0 → false");
});

test("stick-slip: the stuck intervals are bands and the run's sliding notes are listed, naming the element", async ({ page }) => {
  await openFresh(page);
  await uploadAndRun(page, STICK_SLIP, "Stick-slip");
  const chart = page.getByTestId("chart-0");
  const bands = chart.getByTestId("event-band");
  expect(await bands.count()).toBeGreaterThanOrEqual(6);
  const first = bands.first();
  expect(Number(await first.getAttribute("data-from"))).toBe(0);
  // At rest it sticks until the drive exceeds the friction: F0 sin(w t) = Fc, t = asin(Fc / F0) / w.
  expect(Number(await first.getAttribute("data-to"))).toBeCloseTo(Math.asin(1 / 1.5) / 2, 3);
  await expect(page.getByTestId("event-count")).toHaveText(/^\d+ switching events$/);

  const warnings = page.getByTestId("run-warning");
  await expect(warnings.first()).toHaveAttribute("data-code", "sliding");
  await expect(warnings.first()).toContainText("'friction'");
  await expect(warnings.first()).toHaveClass(/bs-diagnostic severity-info/);
  await warnings.first().click();
  await expect(page.getByTestId("inspector")).toHaveAttribute("data-element", "friction");
});
