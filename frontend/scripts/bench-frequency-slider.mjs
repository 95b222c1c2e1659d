/**
 * Slider move -> new Bode plot, in the browser (issue #14's target: under 100 ms).
 *
 *   cd frontend && node scripts/bench-frequency-slider.mjs [--moves 30] [--url http://127.0.0.1:8000]
 *
 * Without --url it starts its own server (`bondstudio serve` on a free loopback port, a temporary
 * data folder, the built editor in dist/). It opens the pretensioned string tube in Debian's
 * Chromium, shows the Frequency tab, then moves the Ks1 slider one step at a time: each move is
 * timed from the slider's input event to the first animation frame after the Bode plot holds the
 * new answer (its data-seq changed). Prints the median and p95 over the moves, with the 3D view
 * hidden (the editor's own path) and shown (headless Chromium renders WebGL in software, on the
 * editor's main thread: a real GPU is much faster).
 */
import { chromium } from "@playwright/test";
import { spawn } from "node:child_process";
import { mkdtempSync } from "node:fs";
import { createServer } from "node:net";
import { tmpdir } from "node:os";
import { join } from "node:path";

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 ? args[i + 1] : fallback;
};
const MOVES = Number(option("moves", "30"));

function freePort() {
  return new Promise((resolve) => {
    const s = createServer();
    s.listen(0, "127.0.0.1", () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

async function startServer() {
  const port = await freePort();
  const data = mkdtempSync(join(tmpdir(), "bondstudio-bench-"));
  const child = spawn("../.venv/bin/bondstudio", ["serve", "--port", String(port), "--data", data], {
    env: { ...process.env, BONDSTUDIO_FRONTEND: join(process.cwd(), "dist"), BONDSTUDIO_LOG_LEVEL: "warning" },
    stdio: "inherit",
  });
  const url = `http://127.0.0.1:${port}`;
  for (let i = 0; i < 300; i++) {
    try {
      if ((await fetch(`${url}/api/health`)).ok) return { url, stop: () => child.kill() };
    } catch {
      /* not up yet */
    }
    await new Promise((r) => setTimeout(r, 100));
  }
  child.kill();
  throw new Error("the server did not start");
}

/** One slider step in the page, timed to the frame that shows the Bode plot's new answer. */
function moveOnce() {
  return new Promise((resolve, reject) => {
    const bode = document.querySelector('[data-testid="freq-bode"]');
    const slider = document.querySelector('[data-testid="slider-Ks1"]');
    if (!bode || !slider) return reject(new Error("no Bode plot or Ks1 slider"));
    const before = bode.getAttribute("data-seq");
    const observer = new MutationObserver(() => {
      const now = document.querySelector('[data-testid="freq-bode"]');
      if (now && now.getAttribute("data-seq") !== before) {
        observer.disconnect();
        requestAnimationFrame(() => resolve(performance.now() - t0));
      }
    });
    observer.observe(document.body, { subtree: true, attributes: true, attributeFilter: ["data-seq"], childList: true });
    const set = Object.getOwnPropertyDescriptor(HTMLInputElement.prototype, "value").set;
    const step = Number(slider.step) || (Number(slider.max) - Number(slider.min)) / 100;
    const next = Number(slider.value) + step <= Number(slider.max) ? Number(slider.value) + step : Number(slider.min);
    const t0 = performance.now();
    set.call(slider, String(next));
    slider.dispatchEvent(new Event("input", { bubbles: true }));
    slider.dispatchEvent(new Event("change", { bubbles: true }));
    setTimeout(() => reject(new Error("no new Bode plot within 10 s")), 10_000);
  });
}

const server = option("url") ? { url: option("url"), stop: () => {} } : await startServer();
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM_PATH ?? "/usr/bin/chromium", args: ["--no-sandbox"] });
try {
  const page = await browser.newPage({ viewport: { width: 1600, height: 1000 } });
  await page.goto(server.url);
  await page.evaluate(() => window.localStorage.clear());
  await page.goto(server.url);
  await page.getByTestId("open").click();
  await page.getByTestId("library-string_tube_unlike_pretensioned").click();
  await page.getByTestId("tab-frequency").click();
  await page.locator('[data-testid="frequency-panel"][data-status="ok"]').waitFor({ timeout: 60_000 });
  await page.getByTestId("slider-Ks1").scrollIntoViewIfNeeded();
  const measure = async (what) => {
    const times = [];
    for (let i = 0; i < MOVES + 3; i++) {
      const ms = await page.evaluate(moveOnce);
      if (i >= 3) times.push(ms); // the first moves warm the caches
    }
    times.sort((a, b) => a - b);
    const at = (q) => times[Math.min(times.length - 1, Math.floor(q * times.length))];
    console.log(`slider move -> new Bode plot (string tube, ${what}, ${times.length} moves): median ${at(0.5).toFixed(1)} ms, p95 ${at(0.95).toFixed(1)} ms (target < 100 ms)`);
  };
  // The 3D view is a same-origin frame: its WebGL work (software rendering when headless) shares
  // the editor's main thread, so the editor's own path is measured with it hidden, then with it.
  await page.getByTestId("view3d-toggle").dispatchEvent("click");
  await measure("3D view hidden");
  await page.getByTestId("view3d-toggle").dispatchEvent("click");
  await page.waitForTimeout(3000);
  await measure("3D view shown");
} finally {
  await browser.close();
  server.stop();
}
