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
  // The same result: every series both have. Which of them a page holds depends on its last run
  // (a run after an edit, or a slider's, answers only what is plotted and what the 3D view reads).
  const shared = Object.keys(mine.series).filter((name) => name in theirs.series);
  expect(shared).toEqual(expect.arrayContaining(["thetaA", "thetaP", "omegaA", "omegaP", "F1"]));
  for (const name of shared) expect(theirs.series[name]).toEqual(mine.series[name]);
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

test("a shared model is tuned without a copy: a slider re-plots over the live channel, nothing else changes, nothing is kept, Reset goes back", async ({ page, browser, request }) => {
  await openFresh(page);
  await openLibrary(page, "string_tube_unlike");
  const { url } = await shareLink(page);
  const other = await openInFreshContext(browser, url);
  await expect(other.getByTestId("read-only")).toBeVisible();
  await expect(other.getByTestId("tuned")).toHaveCount(0);
  const shared = await editorState<{ doc: unknown; F1: (number | null)[] }>(other, "(s) => ({ doc: s.doc, F1: s.result.series.F1 })");
  const tensions = other.locator('[data-testid^="chart-"][data-signals="F1,F2"]');
  const before = await tensions.getAttribute("data-checksum");
  const models = (await (await request.get("/api/models")).json()).length;

  // The student pulls the finger-torque slider: the plot follows, over the live channel.
  expect(await other.evaluate(() => (window as unknown as { bondstudio: { sync: { live: unknown } } }).bondstudio.sync.live !== null)).toBe(true);
  const slider = other.getByTestId("slider-tau0");
  await slider.scrollIntoViewIfNeeded();
  const b = (await slider.boundingBox())!;
  await other.mouse.move(b.x + b.width * 0.25, b.y + b.height / 2);
  await other.mouse.down();
  for (let i = 1; i <= 6; i++) await other.mouse.move(b.x + b.width * (0.25 + i * 0.08), b.y + b.height / 2);
  await other.mouse.up();
  await expect(tensions).not.toHaveAttribute("data-checksum", before!);
  const tau0 = await editorState<number>(other, "(s) => s.doc.parameters.tau0.value");
  expect(tau0).toBeGreaterThan(0.0005);
  await expect.poll(() => editorState<number>(other, "(s) => Math.max(...s.result.series.F1)")).toBeGreaterThan(Math.max(...(shared.F1 as number[])) * 1.3);
  await expect(other.getByTestId("tuned")).toHaveText("tau0 tuned");
  expect(await other.evaluate(() => (window as unknown as { bondstudio: { sync: { live: unknown } } }).bondstudio.sync.live !== null)).toBe(true);
  await expect(other.getByTestId("dirty")).toHaveCount(0); // tuning is not unsaved work

  // Still read-only: no delete, no removing a parameter, no save.
  for (const id of ["action-delete", "action-save", "action-reverse"]) await expect(other.getByTestId(id)).toBeHidden();
  await expect(other.getByTestId("action-undo")).toBeVisible(); // undoes a pull
  const count = await editorState<number>(other, "(s) => s.doc.elements.length");
  await other.getByTestId("element-RjA").click();
  await other.keyboard.press("Delete");
  await expect(other.getByTestId("message")).toContainText("only its parameters can be tuned");
  expect(await editorState<number>(other, "(s) => s.doc.elements.length")).toBe(count);
  await expect(other.getByTestId("parameter-tau0").getByText("remove")).toHaveCount(0);
  await expect(other.getByTestId("new-parameter-name")).toHaveCount(0);
  await other.keyboard.press("Control+s");
  await expect(other.getByTestId("message")).toContainText("nothing of it is saved");
  // Only tau0 moved: the document is the shared one but for that value.
  const now = await editorState<{ parameters: Record<string, { value: unknown }> }>(other, "(s) => s.doc");
  const expected = structuredClone(shared.doc) as { parameters: Record<string, { value: unknown }> };
  expected.parameters.tau0.value = tau0;
  expect(now).toEqual(expected);
  // Nothing written: no draft in this browser, no model on the server.
  await other.waitForTimeout(500); // longer than the draft's delay
  expect(await other.evaluate(() => Object.keys(window.localStorage).filter((k) => k.startsWith("bondstudio:draft")))).toEqual([]);
  expect((await (await request.get("/api/models")).json()).length).toBe(models);

  // Reset: the shared values, and the shared result again.
  await other.getByTestId("reset-tuning").click();
  await expect(other.getByTestId("tuned")).toHaveCount(0);
  expect(await editorState<unknown>(other, "(s) => s.doc")).toEqual(shared.doc);
  await expect.poll(() => editorState<(number | null)[]>(other, "(s) => s.result.series.F1")).toEqual(shared.F1);
  await expect(tensions).toHaveAttribute("data-checksum", before!);
  await expect(other.getByTestId("read-only")).toBeVisible();
  await keepScreenshot(other, "shared-tuned.png");
  await other.context().close();
});
