import { defineConfig } from "@playwright/test";
import { mkdtempSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";

/**
 * End-to-end tests: the real server (`bondstudio serve`, which serves the built editor from
 * frontend/dist) with a fresh data folder, driven in Debian's Chromium.
 *
 * BONDSTUDIO_E2E_LANES=2 runs the specs in two lanes at once, each lane one worker with its own
 * server (lane "a" on BONDSTUDIO_E2E_PORT, default 8765; lane "b" 100 above it) and data folder
 * (a spec may count the saved models, so two specs must never share a server at the same time).
 * Lane "a" takes the specs listed below, lane "b" every other one. One lane is the default: on
 * a 2-core machine two Chromiums rendering the 3D view in software starve each other (measured:
 * five specs timed out in two lanes, none in one), so two lanes pay only on a machine with more.
 * BONDSTUDIO_E2E_WORKERS=N serves with `bondstudio serve --workers N` (default 1).
 */
const PORT = Number(process.env.BONDSTUDIO_E2E_PORT ?? 8765);
// BONDSTUDIO_E2E_WORKERS=2 serves with `--workers 2` (the 3D view then goes through its own process).
const SERVER_WORKERS = Number(process.env.BONDSTUDIO_E2E_WORKERS ?? 1);
const LANES = process.env.BONDSTUDIO_E2E_LANES === "2" ? 2 : 1;
const LANE_A = [
  "presenter-tour.spec.ts",
  "modules.spec.ts",
  "security.spec.ts",
  "share.spec.ts",
  "exports.spec.ts",
  "editing.spec.ts",
  "view3d.spec.ts",
  "frequency.spec.ts",
  "drawing.spec.ts",
].map((f) => `**/${f}`);

function server(lane: number) {
  const data = mkdtempSync(join(tmpdir(), "bondstudio-e2e-"));
  const port = PORT + 100 * lane;
  return {
    command: `../.venv/bin/bondstudio serve --port ${port} --data ${data} --workers ${SERVER_WORKERS}`,
    url: `http://127.0.0.1:${port}/api/health`,
    reuseExistingServer: process.env.BONDSTUDIO_E2E_REUSE === "1",
    timeout: 60_000,
    stdout: "pipe" as const,
    stderr: "pipe" as const,
    env: { BONDSTUDIO_FRONTEND: join(process.cwd(), "dist"), BONDSTUDIO_LOG_LEVEL: "warning" },
  };
}

const lanes =
  LANES === 1
    ? [{ name: "all", workers: 1, use: { baseURL: `http://127.0.0.1:${PORT}` } }]
    : [
        { name: "a", workers: 1, testMatch: LANE_A, use: { baseURL: `http://127.0.0.1:${PORT}` } },
        { name: "b", workers: 1, testIgnore: LANE_A, use: { baseURL: `http://127.0.0.1:${PORT + 100}` } },
      ];

export default defineConfig({
  testDir: "e2e",
  // A whole spec on a busy 2-core machine: the longest (building a graph by mouse, the finger
  // model with its 3D view) take 70-80 s alone.
  timeout: 150_000,
  expect: { timeout: 15_000 },
  fullyParallel: false,
  workers: LANES,
  // One retry on CI: a shared, busy machine can stall a browser; a retried test is still reported as flaky.
  retries: process.env.CI ? 1 : 0,
  reporter: [["list"]],
  outputDir: "test-results",
  use: {
    viewport: { width: 1600, height: 1000 },
    trace: "retain-on-failure",
    screenshot: "only-on-failure",
    launchOptions: {
      executablePath: process.env.CHROMIUM_PATH ?? "/usr/bin/chromium",
      args: ["--no-sandbox", "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run"],
    },
  },
  projects: lanes,
  webServer: lanes.map((_, lane) => server(lane)),
});
