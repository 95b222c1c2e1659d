import { defineConfig } from "@playwright/test";
import { mkdtempSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";

/**
 * End-to-end tests: the real server (`bondstudio serve`, which serves the built editor from
 * frontend/dist) with a fresh data folder, driven in Debian's Chromium.
 */
const PORT = Number(process.env.BONDSTUDIO_E2E_PORT ?? 8765);
const data = mkdtempSync(join(tmpdir(), "bondstudio-e2e-"));

export default defineConfig({
  testDir: "e2e",
  timeout: 90_000,
  expect: { timeout: 15_000 },
  fullyParallel: false,
  workers: 1,
  // One retry on CI: a shared, busy machine can stall a browser; a retried test is still reported as flaky.
  retries: process.env.CI ? 1 : 0,
  reporter: process.env.CI ? [["list"]] : [["list"]],
  outputDir: "test-results",
  use: {
    baseURL: `http://127.0.0.1:${PORT}`,
    viewport: { width: 1600, height: 1000 },
    trace: "retain-on-failure",
    screenshot: "only-on-failure",
    launchOptions: {
      executablePath: process.env.CHROMIUM_PATH ?? "/usr/bin/chromium",
      args: ["--no-sandbox", "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run"],
    },
  },
  webServer: {
    command: `../.venv/bin/bondstudio serve --port ${PORT} --data ${data}`,
    url: `http://127.0.0.1:${PORT}/api/health`,
    reuseExistingServer: process.env.BONDSTUDIO_E2E_REUSE === "1",
    timeout: 60_000,
    stdout: "pipe",
    stderr: "pipe",
    env: { BONDSTUDIO_FRONTEND: join(process.cwd(), "dist"), BONDSTUDIO_LOG_LEVEL: "warning" },
  },
});
