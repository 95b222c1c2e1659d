import { expect, test } from "@playwright/test";
import { keepScreenshot, openFresh } from "./helpers";

test("the library tour shows each model's description and the paper's figures; Open and run opens it ready", async ({ page, request }) => {
  await openFresh(page);
  const library = (await (await request.get("/api/library")).json()) as { name: string; description: string }[];
  await page.getByTestId("tour-button").click();
  await expect(page.getByTestId("tour")).toHaveAttribute("data-model", library[0].name);
  await expect(page.getByTestId("tour-description")).toHaveText(library[0].description);
  // Walk to the unlike string-tube model: its plots reproduce Figs. 8, 9 and 11.
  const at = library.findIndex((m) => m.name === "string_tube_unlike");
  for (let i = 0; i < at; i++) await page.getByTestId("tour-next").click();
  await expect(page.getByTestId("tour")).toHaveAttribute("data-model", "string_tube_unlike");
  const doc = await (await request.get("/api/library/string_tube_unlike")).json();
  const figures = [...new Set((doc.plots as { figure?: string }[]).map((p) => p.figure).filter(Boolean))];
  await expect(page.getByTestId("tour-figure")).toHaveCount(figures.length);
  for (const f of figures) await expect(page.locator(`[data-testid="tour-figure"][data-figure="${f}"]`)).toBeVisible();
  await keepScreenshot(page, "tour.png");
  await page.getByTestId("tour-open").click();
  await expect(page.getByTestId("tour")).toHaveCount(0);
  await expect(page.getByTestId("doc-name")).toContainText(doc.name);
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok", { timeout: 30_000 });
});

test("presenter mode: larger fonts and thicker bonds, kept across a reload", async ({ page }) => {
  await openFresh(page);
  await page.getByTestId("open").click();
  await page.getByTestId("library-string_tube_unlike").click();
  const line = page.getByTestId("bond-b4").locator("path").nth(1);
  const before = await line.evaluate((p) => parseFloat(getComputedStyle(p).strokeWidth));
  const font = await page.getByTestId("element-JA").evaluate((e) => parseFloat(getComputedStyle(e).fontSize));
  await page.getByTestId("presenter").click();
  await expect(page.getByTestId("presenter")).toHaveAttribute("aria-pressed", "true");
  expect(await line.evaluate((p) => parseFloat(getComputedStyle(p).strokeWidth))).toBeGreaterThan(before);
  expect(await page.getByTestId("element-JA").evaluate((e) => parseFloat(getComputedStyle(e).fontSize))).toBeGreaterThan(font);
  await page.getByTestId("action-fit-view").click();
  await keepScreenshot(page, "presenter.png");
  await page.reload();
  await expect(page.getByTestId("presenter")).toHaveAttribute("aria-pressed", "true");
  await page.getByTestId("presenter").click();
  await expect(page.getByTestId("presenter")).toHaveAttribute("aria-pressed", "false");
});
