// Take screenshots of the editor for docs/screenshots:
//   node scripts/screenshot.mjs URL OUT.png [library-model] [--size 1920x1080] [--presenter]
// WebGL (the 3D view) renders through SwiftShader; --presenter turns presenter mode on first.
import { chromium } from "@playwright/test";

const args = process.argv.slice(2);
const flag = (name) => {
  const i = args.indexOf(name);
  if (i < 0) return undefined;
  const [, value] = args.splice(i, 2);
  return value;
};
const size = flag("--size") ?? "1600x1000";
const presenter = args.includes("--presenter");
const [url = "http://127.0.0.1:8765/", out = "/tmp/shot.png", model] = args.filter((a) => a !== "--presenter");
const [width, height] = size.split("x").map(Number);

const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run",
    "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"],
});
const page = await browser.newPage({ viewport: { width, height } });
page.on("console", (m) => m.type() !== "log" && console.log("console:", m.type(), m.text()));
page.on("pageerror", (e) => console.log("pageerror:", e.message));
await page.goto(url);
await page.evaluate((on) => window.localStorage.setItem("bondstudio:presenter", on ? "1" : "0"), presenter);
await page.goto(url);
await page.waitForSelector('[data-testid="presenter"]');
if (model) {
  await page.getByTestId("open").click();
  await page.getByTestId(`library-${model}`).click();
  await page.waitForSelector('[data-testid="diagnostics"][data-status="ok"]');
  await page.getByTestId("run").click();
  await page.waitForSelector('[data-testid="plots"][data-status="ok"]');
  await page.waitForTimeout(400);
}
if (await page.getByTestId("view3d-frame").count()) {
  // the viewer's read-outs appear once the scene has its result; then let WebGL draw
  const frame = page.frameLocator('[data-testid="view3d-frame"]');
  await frame.locator("canvas").first().waitFor({ timeout: 30_000 }).catch(() => console.log("3D view: no canvas"));
  await page.waitForTimeout(2500);
  // headless Chromium's software-rendering notice is not what a projector shows
  const notice = frame.locator(".mantine-Notification-closeButton");
  if (await notice.count()) await notice.first().click();
  await page.waitForTimeout(300);
}
await page.screenshot({ path: out });
await browser.close();
