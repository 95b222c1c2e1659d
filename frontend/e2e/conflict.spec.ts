import { expect, test } from "@playwright/test";
import { drawBond, drawTwoEffortsOnAJunction, dropElement, keepScreenshot, openFresh, openLibrary, selectElement, setField, waitForAnalysis } from "./helpers";

test("two efforts on one 0-junction: the conflict is named, coloured, and clicking it selects the culprits", async ({ page }) => {
  await openFresh(page);
  await drawTwoEffortsOnAJunction(page);
  await waitForAnalysis(page);

  const conflict = page.locator('[data-testid="diagnostic"][data-code="causal-conflict"]').first();
  await expect(conflict).toBeVisible();
  await expect(conflict).toContainText(/Se1|Se2/);
  await expect(page.getByTestId("bond-b2")).toHaveAttribute("data-kind", "conflict");
  await expect(page.getByTestId("legend")).toContainText("causal conflict");

  // Clicking the diagnostic selects the elements and bonds it names.
  await page.getByTestId("canvas").click({ position: { x: 900, y: 400 } });
  await conflict.click();
  await expect(page.locator('[data-testid="element-Se2"]')).toHaveClass(/selected/);
  await expect(page.locator('[data-testid="element-Se1"]')).toHaveClass(/selected/);
  await keepScreenshot(page, "conflict.png");

  // Mending it (Delete the second source) clears the conflict.
  await page.getByTestId("canvas").click({ position: { x: 900, y: 400 } });
  await page.getByTestId("element-Se2").click();
  await expect(page.getByTestId("inspector")).toHaveAttribute("data-element", "Se2");
  await page.keyboard.press("Delete");
  await waitForAnalysis(page);
  await expect(page.locator('[data-testid="diagnostic"][data-code="causal-conflict"]')).toHaveCount(0);
  await expect(page.getByTestId("bond-b1")).toHaveAttribute("data-kind", "integral");
});

test("a bad expression is refused by the server and shown next to its field", async ({ page }) => {
  await openFresh(page);
  await dropElement(page, "Se", 100, 100);
  await dropElement(page, "1", 350, 100);
  await dropElement(page, "I", 600, 100);
  await drawBond(page, "Se1", "j1_1");
  await drawBond(page, "j1_1", "I1");
  await selectElement(page, "Se1");
  await setField(page, "param-effort", "0.5*sin(pi*t");
  await expect(page.getByTestId("param-effort-error")).toContainText("never closed");
  await expect(page.locator('[data-testid="diagnostic"][data-code="bad-expression"]')).toContainText("Se1");
  await setField(page, "param-effort", "0.5*sin(pi*t)");
  await expect(page.getByTestId("param-effort-error")).toHaveCount(0);
  await waitForAnalysis(page);
  await expect(page.getByTestId("bond-b2")).toHaveAttribute("data-kind", "integral");
});

test("rigid strings: the passive inertia's derivative causality is coloured and named", async ({ page }) => {
  await openFresh(page);
  await openLibrary(page, "string_tube_unlike_rigid");
  const derivative = page.locator('[data-testid="diagnostic"][data-code="derivative-causality"]');
  await expect(derivative).toContainText("JP");
  const bonds = await derivative.evaluate(() => {
    const s = (window as unknown as { bondstudio: { store: { getState(): { analysis: { diagnostics: { code: string; bonds: string[] }[] } } } } }).bondstudio.store.getState();
    return s.analysis.diagnostics.find((d) => d.code === "derivative-causality")!.bonds;
  });
  expect(bonds.length).toBeGreaterThan(0);
  for (const b of bonds) await expect(page.getByTestId(`bond-${b}`)).toHaveAttribute("data-kind", "derivative");
  // It still runs: the linear dependent inertia is eliminated by the engine.
  await page.getByTestId("run").click();
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok");
});
