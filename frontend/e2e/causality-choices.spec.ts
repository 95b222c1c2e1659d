import { expect, test } from "@playwright/test";
import { editorState, keepScreenshot, openFresh, openLibrary, waitForAnalysis } from "./helpers";

/**
 * "Show the other valid assignments" (issue #18): the rigid string tube has a free choice (either
 * inertia may take derivative causality). Step to the other assignment: the canvas shows its
 * strokes, its equations stand beside the current ones with the differing lines marked; Apply
 * fixes the stroke it needs, and SCAP makes it from then on.
 */
test.use({ viewport: { width: 1280, height: 720 } });

test("step to another valid causal assignment, see the differing equation lines, apply it", async ({ page }) => {
  await openFresh(page);
  await openLibrary(page, "string_tube_unlike_rigid");
  expect(await editorState<Record<string, string>>(page, "(s) => s.analysis.storage")).toMatchObject({ JA: "integral", JP: "derivative" });

  const panel = page.getByTestId("causal-choices");
  await panel.scrollIntoViewIfNeeded();
  await page.getByTestId("choices-list").click();
  await expect(page.getByTestId("choices-position")).toHaveAttribute("data-count", "2");
  await expect(page.getByTestId("choices-apply")).toBeDisabled(); // the first is SCAP's own

  await page.getByTestId("choices-next").click();
  await expect(page.getByTestId("choices-position")).toContainText("derivative causality: JA");
  // the canvas draws the other assignment's strokes
  const strokes = await editorState<Record<string, string>>(page, "(s) => s.overlay.strokes");
  const current = await editorState<Record<string, string>>(page, "(s) => s.analysis.causality");
  expect(strokes.b2).not.toBe(current.b2);
  await expect(page.getByTestId("bond-b2")).toHaveAttribute("data-causality", strokes.b2);
  // the differing lines are marked on both sides, and some lines are the same
  await expect(page.locator('[data-testid="choice-other-line"][data-differs="true"]').first()).toBeVisible();
  await expect(page.locator('[data-testid="choice-current-line"][data-differs="true"]').first()).toBeVisible();
  await expect(page.locator('[data-testid="choice-other-line"] .katex').first()).toBeVisible();
  await panel.scrollIntoViewIfNeeded();
  await keepScreenshot(page, "causality-choices.png");

  await page.getByTestId("choices-apply").click();
  await waitForAnalysis(page);
  await expect.poll(() => editorState<Record<string, string>>(page, "(s) => s.analysis.storage")).toMatchObject({ JA: "derivative", JP: "integral" });
  expect(await editorState<unknown>(page, '(s) => s.doc.bonds.find((b) => b.id === "b2").causality')).toEqual({ stroke: strokes.b2, strength: "fixed" });
  // the fixed stroke is said in the bond's inspector, and can be freed
  await page.evaluate(() =>
    (window as unknown as { bondstudio: { store: { select(s: { elements: string[]; bonds: string[] }): void } } }).bondstudio.store.select({ elements: [], bonds: ["b2"] }),
  );
  await expect(page.getByTestId("bond-override")).toContainText("fixed by hand");
  // a source says it imposes its value on its bond as drawn
  await page.evaluate(() =>
    (window as unknown as { bondstudio: { store: { select(s: { elements: string[]; bonds: string[] }): void } } }).bondstudio.store.select({ elements: ["tauA"], bonds: [] }),
  );
  await expect(page.getByTestId("source-direction")).toContainText("Imposes its effort on bond b1 as drawn");
  await expect(page.getByTestId("source-direction")).toHaveAttribute("data-inward", "false");
});
