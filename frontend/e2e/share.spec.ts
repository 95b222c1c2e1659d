import { expect, test, type Browser, type Page } from "@playwright/test";
import { editorState, keepScreenshot, openFresh, openLibrary, waitForAnalysis } from "./helpers";

type Series = Record<string, (number | null)[]>;

async function shareLink(page: Page): Promise<{ url: string; kind: string }> {
  await page.getByTestId("share").click();
  const input = page.getByTestId("share-url");
  await expect(input).toBeVisible();
  const url = await input.inputValue();
  const kind = (await input.getAttribute("data-kind")) ?? "";
  await page.getByTestId("share-dialog").locator('button[aria-label="Close"]').click();
  return { url, kind };
}

/** Open a link in a fresh browser context (no storage, no draft) and wait for its result. */
async function openInFreshContext(browser: Browser, url: string): Promise<Page> {
  const context = await browser.newContext({ viewport: { width: 1600, height: 1000 } });
  const page = await context.newPage();
  await page.goto(url);
  await waitForAnalysis(page);
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok", { timeout: 30_000 });
  return page;
}

test("a share link carrying the document opens the same model, with its changed parameter, and the same result", async ({ page, browser }) => {
  await openFresh(page);
  await openLibrary(page, "string_tube_unlike");
  // A parameter changed and a plot removed: the link carries both.
  await page.evaluate(() => {
    const w = window as unknown as { bondstudio: { store: { apply(l: string, f: (d: unknown) => unknown): void } } };
    w.bondstudio.store.apply("tune", (d) => {
      const doc = d as { parameters: Record<string, { value: number }>; plots: unknown[] };
      return { ...doc, parameters: { ...doc.parameters, tau0: { ...doc.parameters.tau0, value: 0.05 } }, plots: doc.plots.slice(0, 2) };
    });
  });
  await page.getByTestId("run").click();
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok");
  const { url, kind } = await shareLink(page);
  expect(kind).toBe("doc");
  expect(url).toMatch(/#doc=[A-Za-z0-9_-]+$/);
  const mine = await editorState<{ doc: unknown; series: Series }>(page, "(s) => ({ doc: s.doc, series: s.result.series })");

  const other = await openInFreshContext(browser, url);
  await expect(other.getByTestId("read-only")).toBeVisible();
  const theirs = await editorState<{ doc: unknown; series: Series }>(other, "(s) => ({ doc: s.doc, series: s.result.series })");
  expect(theirs.doc).toEqual(mine.doc);
  expect(Object.keys(theirs.series).sort()).toEqual(Object.keys(mine.series).sort());
  for (const name of ["thetaA", "thetaP", "F1"]) expect(theirs.series[name]).toEqual(mine.series[name]);
  await expect(other.locator('[data-testid^="chart-"]')).toHaveCount(2);
  await keepScreenshot(other, "shared.png");

  // Read-only: an edit is refused; "Make a copy" makes it editable (and unsaved).
  const count = await editorState<number>(other, "(s) => s.doc.elements.length");
  await other.getByTestId("element-RjA").click();
  await other.keyboard.press("Delete");
  await expect(other.getByTestId("message")).toContainText("read-only");
  expect(await editorState<number>(other, "(s) => s.doc.elements.length")).toBe(count);
  await other.getByTestId("make-copy").click();
  await expect(other.getByTestId("read-only")).toHaveCount(0);
  expect(new URL(other.url()).hash).toBe("");
  await other.getByTestId("element-RjA").click();
  await other.keyboard.press("Delete");
  expect(await editorState<number>(other, "(s) => s.doc.elements.length")).toBe(count - 1);
  await expect(other.getByTestId("dirty")).toBeVisible();
  await other.context().close();
});

test("a saved model is shared by its id", async ({ page, browser }) => {
  await openFresh(page);
  await openLibrary(page, "string_tube_like");
  await page.getByTestId("action-save").click();
  await expect(page.getByTestId("message")).toContainText("Saved");
  const id = await editorState<string>(page, "(s) => s.saved.id");
  const { url, kind } = await shareLink(page);
  expect(kind).toBe("model");
  expect(url).toContain(`#model=${id}`);
  await page.getByTestId("run").click();
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok");
  const mine = await editorState<Series>(page, "(s) => s.result.series");

  const other = await openInFreshContext(browser, url);
  await expect(other.getByTestId("doc-name")).toContainText(await editorState<string>(page, "(s) => s.doc.name"));
  const theirs = await editorState<Series>(other, "(s) => s.result.series");
  expect(theirs.thetaP).toEqual(mine.thetaP);
  await other.context().close();
});
