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
  // the viewer's read-outs appear once the scene has its result
  await expect(frame.getByText(/thetaA = /)).toBeVisible({ timeout: 30_000 });
  // out of the way: the software-rendering notice and viser's own panel (the editor has the controls)
  const notice = frame.locator(".mantine-Notification-closeButton");
  if (await notice.count()) await notice.first().click();
  await frame.getByText("Connected").click();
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
