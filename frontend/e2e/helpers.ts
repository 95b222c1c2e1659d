/** Helpers for driving the editor in end-to-end tests, by its stable data-testid attributes. */
import { expect, type Page } from "@playwright/test";

/** Open the editor on a fresh document (no draft kept from an earlier test). */
export async function openFresh(page: Page): Promise<void> {
  await page.goto("/");
  await page.evaluate(() => window.localStorage.clear());
  await page.goto("/");
  await expect(page.getByTestId("palette-Se")).toBeVisible();
}

/** Drag an element type from the palette onto the canvas at (x, y) from the canvas's top-left. */
export async function dropElement(page: Page, type: string, x: number, y: number): Promise<void> {
  const canvas = page.getByTestId("canvas");
  await page.getByTestId(`palette-${type}`).dragTo(canvas, { targetPosition: { x, y } });
}

/** Draw a bond by dragging from one element's knob onto another element. */
export async function drawBond(page: Page, from: string, to: string): Promise<void> {
  const knob = await page.getByTestId(`connect-${from}`).boundingBox();
  const target = await page.getByTestId(`element-${to}`).boundingBox();
  if (!knob || !target) throw new Error(`cannot find ${from} or ${to} on the canvas`);
  await page.mouse.move(knob.x + knob.width / 2, knob.y + knob.height / 2);
  await page.mouse.down();
  await page.mouse.move(target.x + target.width / 2, target.y + target.height / 2, { steps: 6 });
  await page.mouse.up();
}

/** Select an element by clicking it. */
export async function selectElement(page: Page, id: string): Promise<void> {
  await page.getByTestId(`element-${id}`).click();
  await expect(page.getByTestId("inspector")).toHaveAttribute("data-element", id);
}

/** Type a value into a field of the side panel and commit it with Enter. */
export async function setField(page: Page, testid: string, value: string): Promise<void> {
  const field = page.getByTestId(testid);
  await field.fill(value);
  await field.press("Enter");
}

/** The editor's store state, read in the page. */
export async function editorState<T>(page: Page, f: string): Promise<T> {
  return page.evaluate((body) => {
    const store = (window as unknown as { bondstudio: { store: { getState(): unknown } } }).bondstudio.store;
    return new Function("s", `return (${body})(s)`)(store.getState());
  }, f) as Promise<T>;
}

/** Wait until the analysis of the current document has come back. */
export async function waitForAnalysis(page: Page): Promise<void> {
  await expect(page.getByTestId("diagnostics")).toHaveAttribute("data-status", "ok");
}

/** Open a model of the library through the Open dialog. */
export async function openLibrary(page: Page, name: string): Promise<void> {
  await page.getByTestId("open").click();
  await page.getByTestId(`library-${name}`).click();
  await expect(page.getByTestId("open-dialog")).toHaveCount(0);
  await waitForAnalysis(page);
}

/**
 * Keep a screenshot of a main screen: in docs/screenshots with BONDSTUDIO_SCREENSHOTS=1
 * (`npm run screenshots`), else under test-results (so a test run leaves the repository as it was).
 */
export async function keepScreenshot(page: Page, name: string): Promise<void> {
  const dir = process.env.BONDSTUDIO_SCREENSHOTS === "1" ? "../docs/screenshots" : "test-results/screens";
  await page.screenshot({ path: `${dir}/${name}` });
}

/** Turn presenter mode on before the page starts (as a teacher's browser keeps it). */
export async function presenting(page: Page): Promise<void> {
  await page.goto("/");
  await page.evaluate(() => {
    window.localStorage.clear();
    window.localStorage.setItem("bondstudio:presenter", "1");
  });
  await page.goto("/");
  await expect(page.getByTestId("presenter-layout")).toBeVisible();
}

/** Se1 and Se2 both bonded to one 0-junction, which also carries C1: a causal conflict (two efforts). */
export async function drawTwoEffortsOnAJunction(page: Page): Promise<void> {
  await dropElement(page, "Se", 100, 100);
  await dropElement(page, "Se", 100, 300);
  await dropElement(page, "0", 350, 200);
  await dropElement(page, "C", 600, 200);
  await drawBond(page, "Se1", "j0_1");
  await drawBond(page, "Se2", "j0_1");
  await drawBond(page, "j0_1", "C1");
}

/** Drag a slider (by its test id) from a quarter of its width to about two thirds, in 8 moves. */
export async function dragSlider(page: Page, testid: string): Promise<void> {
  const slider = page.getByTestId(testid);
  await slider.scrollIntoViewIfNeeded();
  const box = (await slider.boundingBox())!;
  await page.mouse.move(box.x + box.width * 0.25, box.y + box.height / 2);
  await page.mouse.down();
  for (let i = 1; i <= 8; i++) {
    await page.mouse.move(box.x + box.width * (0.25 + i * 0.05), box.y + box.height / 2);
    await page.waitForTimeout(30);
  }
  await page.mouse.up();
}
