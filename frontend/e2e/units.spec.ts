/**
 * Units (issue #18): a pushed mass on a spring and a damper whose damping is given in kg (a
 * seeded mistake). The analysis names it in the diagnostics list as a warning, with the units
 * found (the model still runs); clicking the warning selects the damper. Typing "10 mm" into
 * the initial stretch x0 (a parameter in m) stores 0.01, and its slider stays.
 */
import { expect, test } from "@playwright/test";
import { editorState, keepScreenshot, waitForAnalysis } from "./helpers";

function seeded() {
  return {
    format: "bondstudio-model",
    version: 2,
    name: "Oscillator with a damping in kg",
    domain: "translation",
    parameters: {
      F0: { value: 1, unit: "N", description: "force amplitude" },
      m: { value: 2, unit: "kg", description: "mass" },
      k: { value: 100, unit: "N/m", description: "spring stiffness" },
      b: { value: 0.5, unit: "kg", description: "damping (its unit is the seeded mistake)" },
      x0: { value: 0.05, unit: "m", description: "initial stretch", min: 0, max: 0.1 },
    },
    elements: [
      { id: "F", type: "Se", parameters: { effort: "F0*sin(3*t)" } },
      { id: "J", type: "1" },
      { id: "M", type: "I", parameters: { inertance: "m" } },
      { id: "K", type: "C", parameters: { stiffness: "k" }, initial: "x0" },
      { id: "D", type: "R", parameters: { resistance: "b" } },
    ],
    bonds: [
      { id: "b1", from: "F", to: "J" },
      { id: "b2", from: "J", to: "M" },
      { id: "b3", from: "J", to: "K" },
      { id: "b4", from: "J", to: "D" },
    ],
    observers: [],
    outputs: {},
    plots: [{ title: "Spring stretch", signals: ["K.q"] }],
    layout: { elements: { F: { x: 0, y: 120 }, J: { x: 180, y: 120 }, M: { x: 180, y: 0 }, K: { x: 360, y: 120 }, D: { x: 180, y: 240 } } },
    simulation: { t_end: 5, points: 501 },
  };
}

test("a unit mistake is a warning naming the element and the units; a value typed in mm is stored in m", async ({ page, request }) => {
  await page.setViewportSize({ width: 1280, height: 720 });
  const saved = await request.post("/api/models", { data: { model: seeded() } });
  expect(saved.status(), await saved.text()).toBe(201);
  const { id } = (await saved.json()) as { id: string };
  await page.goto("/");
  await page.evaluate(() => window.localStorage.clear());
  await page.goto(`/#model=${encodeURIComponent(id)}`);
  await waitForAnalysis(page);

  const warning = page.locator('[data-testid="diagnostic"][data-code="unit-mismatch"]');
  await expect(warning).toHaveCount(1);
  await expect(warning).toContainText("D.resistance: is kg, expected N·s/m");
  await expect(warning).toHaveClass(/severity-warning/);
  // a warning, not an error: the analysis is ok and the model runs
  expect(await editorState<boolean>(page, "(s) => s.analysis.ok")).toBe(true);

  await warning.click();
  await expect(page.getByTestId("inspector")).toHaveAttribute("data-element", "D");
  await page.getByTestId("action-fit-view").click();
  // (cosmetic: the picture is taken once the "opened" notice has faded, if it does soon)
  await expect(page.getByText("Opened the shared model")).toHaveCount(0, { timeout: 15_000 }).catch(() => {});
  await keepScreenshot(page, "units-warning.png");

  // the parameter x0 (in m) takes "10 mm": 0.01 in the document, the slider kept
  const field = page.getByTestId("parameter-value-x0");
  await field.fill("10 mm");
  await field.press("Enter");
  await expect.poll(() => editorState<unknown>(page, "(s) => s.doc.parameters.x0.value")).toBe(0.01);
  await expect(page.getByTestId("slider-x0")).toBeVisible();
  await expect(field).toHaveValue("0.01");
});
