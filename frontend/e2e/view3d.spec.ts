import { expect, test } from "@playwright/test";
import { keepScreenshot, openFresh, openLibrary } from "./helpers";

// WebGL in headless Chromium: software rendering through SwiftShader.
test.use({
  launchOptions: {
    executablePath: process.env.CHROMIUM_PATH ?? "/usr/bin/chromium",
    args: ["--no-sandbox", "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run",
      "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"],
  },
});

/** Share of pixels in the colours of the finger and thumb links (#e0bfa0-like skin), and how many colours there are. */
async function pictureStats(page: import("@playwright/test").Page, png: Buffer) {
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const canvas = document.createElement("canvas");
    canvas.width = img.width;
    canvas.height = img.height;
    const g = canvas.getContext("2d")!;
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, img.width, img.height).data;
    let skin = 0, total = 0;
    const colours = new Set<number>();
    for (let i = 0; i < d.length; i += 4 * 3) {
      const [r, gr, b] = [d[i], d[i + 1], d[i + 2]];
      total++;
      colours.add(((r >> 4) << 8) | ((gr >> 4) << 4) | (b >> 4));
      if (r > 150 && gr > 110 && b > 80 && r - b > 25 && r - gr > 8 && r < 250) skin++;
    }
    return { skin: skin / total, colours: colours.size };
  }, png.toString("base64"));
}

test("the 3D panel of the library model draws the finger and thumb links, and they move with the result", async ({ page }) => {
  await openFresh(page);
  await openLibrary(page, "string_tube_unlike");
  await page.getByTestId("run").click();
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok");
  const frame = page.frameLocator('[data-testid="view3d-frame"]');
  // viser's panel comes folded: opened, its read-outs appear once the scene has its result; folded again
  await frame.getByText("Connected").click({ timeout: 30_000 });
  await expect(frame.getByText(/thetaA = /)).toBeVisible({ timeout: 30_000 });
  await frame.getByText("Connected").click();
  // out of the way: the software-rendering notice
  const notice = frame.locator(".mantine-Notification-closeButton");
  if (await notice.count()) await notice.first().click();
  await page.waitForTimeout(2500); // let WebGL draw
  const first = await page.getByTestId("view3d-frame").screenshot();
  const stats = await pictureStats(page, first);
  console.log(`3D panel: ${(stats.skin * 100).toFixed(1)}% link-coloured pixels, ${stats.colours} colours`);
  expect(stats.colours).toBeGreaterThan(40); // not a blank canvas
  expect(stats.skin).toBeGreaterThan(0.01); // the links are there
  await keepScreenshot(page, "editor-3d.png");

  // play: the links move, so the picture changes
  await page.getByTestId("view3d-play").click();
  await page.waitForTimeout(1500);
  const later = await page.getByTestId("view3d-frame").screenshot();
  expect(later.equals(first)).toBe(false);
});

type Box = { x: number; y: number; width: number; height: number };
const overlap = (a: Box, b: Box) => a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;

test("in the editor viser's panel is folded and no notice covers it; Enlarge and Escape; Pop out opens the session", async ({ page }) => {
  await page.setViewportSize({ width: 1280, height: 720 });
  await openFresh(page);
  await openLibrary(page, "two_link_finger");
  await page.getByTestId("run").click();
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok", { timeout: 60_000 });
  const src = (await page.getByTestId("view3d-frame").getAttribute("src")) ?? "";
  expect(src).toContain("panel=minimized");
  const session = new URL(src, "http://host").searchParams.get("session") ?? "";
  expect(session).toMatch(/^tab-[0-9a-f]{32}$/);

  // viser's control panel: folded to its title bar, and no notice (e.g. software WebGL) over it
  const frame = page.frameLocator('[data-testid="view3d-frame"]');
  const panel = frame.locator(".mantine-Paper-root", { hasText: "Connected" }).first();
  await expect(panel).toBeVisible({ timeout: 30_000 });
  await expect.poll(async () => (await panel.boundingBox())?.height ?? 999, { timeout: 20_000 }).toBeLessThan(70);
  const panelBox = (await panel.boundingBox())!;
  for (const n of await frame.locator(".mantine-Notification-root").all()) {
    const box = await n.boundingBox();
    if (box) expect(overlap(box, panelBox), "a notice covers viser's panel").toBe(false);
  }

  // Enlarge: the same view takes most of the editor; Escape returns it
  const view = page.getByTestId("view3d");
  const small = (await view.boundingBox())!;
  await page.getByTestId("view3d-enlarge").click();
  await expect(view).toHaveAttribute("data-enlarged", "true");
  await expect.poll(async () => (await view.boundingBox())?.width ?? 0).toBeGreaterThan(0.9 * 1280);
  const big = (await view.boundingBox())!;
  expect(big.height).toBeGreaterThan(0.8 * 720);
  await expect(page.getByTestId("view3d-frame")).toHaveAttribute("src", src); // the same page, not reloaded
  await page.keyboard.press("Escape");
  await expect(view).toHaveAttribute("data-enlarged", "false");
  await expect.poll(async () => Math.abs(((await view.boundingBox())?.width ?? 0) - small.width)).toBeLessThan(8);
  await expect(page.getByTestId("view3d-backdrop")).toHaveCount(0);

  // Pop out: a new page on the same session shows the same model
  const [popup] = await Promise.all([page.waitForEvent("popup"), page.getByTestId("view3d-popout").click()]);
  await popup.waitForLoadState();
  const url = new URL(popup.url());
  expect(url.pathname).toBe("/viser/");
  expect(url.searchParams.get("session")).toBe(session);
  await expect(popup.getByText("Two-link finger with compliant joints")).toBeVisible({ timeout: 30_000 });
  await popup.close();
});
