/**
 * The editor on a laptop (issue #13): at 1024x768 and 1280x720 no sideways page scroll, every
 * toolbar command reachable (on the toolbar or in its "More" menu), the plots wider than 300 px;
 * a model opened again keeps its analysis; a share link made from an older revision opens that
 * revision.
 */
import { expect, test, type Page } from "@playwright/test";
import { editorState, keepScreenshot, openFresh, openLibrary, setField, waitForAnalysis } from "./helpers";

/** The test ids of every toolbar button, read where the whole toolbar fits (no "More"). */
async function toolbarCommands(page: Page): Promise<string[]> {
  await page.setViewportSize({ width: 2400, height: 1000 });
  await expect(page.getByTestId("more")).toHaveCount(0);
  return page.getByTestId("toolbar").locator("button[data-testid]").evaluateAll((bs) => bs.map((b) => b.getAttribute("data-testid")!));
}

async function insideViewport(page: Page, testid: string): Promise<boolean> {
  const button = page.getByTestId("toolbar").getByTestId(testid);
  if ((await button.count()) === 0) return false; // in the "More" menu, not drawn until it opens
  const box = await button.boundingBox();
  const width = page.viewportSize()!.width;
  return !!box && box.x >= 0 && box.x + box.width <= width;
}

for (const [width, height] of [[1024, 768], [1280, 720]] as const) {
  test(`at ${width}x${height}: no sideways scroll, every toolbar command reachable, plots wider than 300 px`, async ({ page }) => {
    await openFresh(page);
    await openLibrary(page, "string_tube_unlike");
    const commands = await toolbarCommands(page);
    expect(commands).toEqual(expect.arrayContaining(["open", "action-save", "share", "tour-button", "presenter", "action-undo", "revisions", "action-help"]));
    await page.setViewportSize({ width, height });
    await page.getByTestId("run").click();
    await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok", { timeout: 30_000 });

    const scroll = await page.evaluate(() => ({ content: document.scrollingElement!.scrollWidth, view: window.innerWidth }));
    expect(scroll.content).toBeLessThanOrEqual(scroll.view);
    expect((await page.getByTestId("plots").boundingBox())!.width).toBeGreaterThan(300);
    // Every tab of the bottom panel is inside it (they wrap rather than run off its edge).
    const tabs = (await page.getByTestId("bottom-tabs").boundingBox())!;
    for (const tab of ["plots", "power", "frequency", "study"]) {
      const box = (await page.getByTestId(`tab-${tab}`).boundingBox())!;
      expect(box.x + box.width, `tab ${tab}`).toBeLessThanOrEqual(tabs.x + tabs.width + 0.5);
    }
    // The palette and the side panel scroll down only, never sideways.
    for (const panel of ["palette", "side-panel"]) {
      const over = await page.getByTestId(panel).evaluate((el) => el.scrollWidth - el.clientWidth);
      expect(over, panel).toBeLessThanOrEqual(0);
    }

    const onToolbar: string[] = [];
    for (const id of commands) if (await insideViewport(page, id)) onToolbar.push(id);
    const rest = commands.filter((id) => !onToolbar.includes(id));
    if (rest.length > 0) {
      await page.getByTestId("more").click();
      const menu = page.getByTestId("more-menu");
      for (const id of rest) await expect(menu.getByTestId(id), `${id} in More`).toBeVisible();
      const box = (await menu.boundingBox())!;
      expect(box.x + box.width).toBeLessThanOrEqual(width);
      // A command run from the menu works and closes it: Help, or the last one there.
      const help = rest.includes("action-help") ? "action-help" : null;
      if (help) {
        await expect(async () => {
          if ((await menu.count()) === 0) await page.getByTestId("more").click();
          await menu.getByTestId(help).click({ timeout: 5000 });
          await expect(page.getByTestId("help")).toBeVisible({ timeout: 5000 });
        }).toPass({ timeout: 30_000 });
        await page.keyboard.press("Escape");
      }
      await expect(menu).toHaveCount(0);
    }
    await page.keyboard.press("."); // fit the graph to the canvas of this size
    await page.mouse.move(0, height - 1);
    await page.waitForTimeout(400);
    await keepScreenshot(page, `laptop-${width}x${height}.png`);
  });
}

test.describe("at 1280x720", () => {
  test.use({ viewport: { width: 1280, height: 720 } });

  test("re-opening the same model keeps its analysis, and Run runs it", async ({ page }) => {
    await openFresh(page);
    await openLibrary(page, "active_prosthesis");
    await openLibrary(page, "active_prosthesis");
    await waitForAnalysis(page);
    expect(await editorState<boolean>(page, "(s) => s.analysis !== null && s.analysis.ok")).toBe(true);
    await expect(page.getByTestId("equations")).not.toContainText("No state equations yet");
    await page.getByTestId("run").click();
    await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok", { timeout: 30_000 });
  });

  test("a share link made from an older revision opens that revision", async ({ page, browser }) => {
    await openFresh(page);
    await openLibrary(page, "string_tube_unlike");
    await page.getByTestId("action-save").click();
    await expect(page.getByTestId("message")).toContainText("revision 1");
    await setField(page, "parameter-value-tau0", "0.0015");
    await page.keyboard.press("Control+s");
    await expect(page.getByTestId("message")).toContainText("revision 2");

    await page.getByTestId("more").click();
    await page.getByTestId("more-menu").getByTestId("revisions").click();
    await page.getByTestId("revision-1").click();
    await expect.poll(() => editorState<number>(page, "(s) => s.doc.parameters.tau0.value")).toBe(0.0005);
    await page.getByTestId("share").click();
    const url = await page.getByTestId("share-url").inputValue();
    expect(url).toMatch(/&rev=1$/);

    const other = await (await browser.newContext({ viewport: { width: 1280, height: 720 } })).newPage();
    await other.goto(url);
    await waitForAnalysis(other);
    await expect(other.getByTestId("read-only")).toBeVisible();
    expect(await editorState<number>(other, "(s) => s.doc.parameters.tau0.value")).toBe(0.0005);
  });
});
