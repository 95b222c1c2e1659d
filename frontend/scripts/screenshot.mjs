// Take screenshots of the editor for docs/screenshots: node scripts/screenshot.mjs URL OUT.png [library-model]
import { chromium } from "@playwright/test";

const [url = "http://127.0.0.1:8765/", out = "/tmp/shot.png", model] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run"],
});
const page = await browser.newPage({ viewport: { width: 1600, height: 1000 } });
page.on("console", (m) => console.log("console:", m.type(), m.text()));
page.on("pageerror", (e) => console.log("pageerror:", e.message));
await page.goto(url);
await page.waitForSelector('[data-testid="palette-Se"]');
if (model) {
  await page.getByTestId("open").click();
  await page.getByTestId(`library-${model}`).click();
  await page.waitForSelector('[data-testid="diagnostics"][data-status="ok"]');
  await page.getByTestId("run").click();
  await page.waitForSelector('[data-testid="plots"][data-status="ok"]');
  await page.waitForTimeout(400);
}
await page.screenshot({ path: out });
await browser.close();
