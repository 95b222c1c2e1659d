/**
 * A server of a spec's own with accounts on (BONDSTUDIO_AUTH=on): the default server of
 * playwright.config.ts has accounts off and stays as it is. Its accounts are made first with
 * `bondstudio users add`, on a fresh data folder removed again by `stop()`; it serves the built
 * editor (dist/) on a free port of 127.0.0.1, without the 3D view unless asked.
 */
import { expect, type Browser, type BrowserContext, type Page } from "@playwright/test";
import { spawn, spawnSync, type ChildProcess } from "node:child_process";
import { mkdtempSync, rmSync } from "node:fs";
import { createServer } from "node:net";
import { tmpdir } from "node:os";
import { join } from "node:path";

const BONDSTUDIO = "../.venv/bin/bondstudio";

export interface Account {
  email: string;
  password: string;
  role: "admin" | "teacher" | "student";
  name?: string;
}

export interface AccountsServer {
  /** `http://127.0.0.1:PORT` */
  url: string;
  stop: () => void;
}

function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const s = createServer();
    s.once("error", reject);
    s.listen(0, "127.0.0.1", () => {
      const address = s.address();
      s.close(() => (typeof address === "object" && address ? resolve(address.port) : reject(new Error("no free port"))));
    });
  });
}

export async function startAccountsServer(name: string, accounts: Account[], options: { viewer?: boolean } = {}): Promise<AccountsServer> {
  const data = mkdtempSync(join(tmpdir(), `bondstudio-e2e-${name}-`));
  const env = { ...process.env, BONDSTUDIO_DATABASE_URL: "", BONDSTUDIO_LOG_LEVEL: "warning" };
  for (const a of accounts) {
    const args = ["users", "--data", data, "add", "--role", a.role, ...(a.name ? ["--name", a.name] : []), a.email, "--password-stdin"];
    const made = spawnSync(BONDSTUDIO, args, { input: a.password + "\n", env, encoding: "utf8" });
    if (made.status !== 0) throw new Error(`bondstudio users add ${a.email}: ${made.stderr}`);
  }
  const port = await freePort();
  const url = `http://127.0.0.1:${port}`;
  const server: ChildProcess = spawn(BONDSTUDIO, ["serve", "--port", String(port), "--data", data], {
    env: { ...env, BONDSTUDIO_AUTH: "on", BONDSTUDIO_FRONTEND: join(process.cwd(), "dist"), ...(options.viewer ? {} : { BONDSTUDIO_VIEWER: "0" }) },
    stdio: "ignore",
  });
  const stop = () => {
    server.kill("SIGTERM");
    rmSync(data, { recursive: true, force: true });
  };
  for (let i = 0; i < 600; i++) {
    try {
      if ((await fetch(`${url}/api/health`)).ok) return { url, stop };
    } catch {
      // not up yet
    }
    await new Promise((r) => setTimeout(r, 100));
  }
  stop();
  throw new Error("the server with accounts on did not start");
}

/** A browser of `base` signed in as `email` (the session and CSRF cookies set by POST /api/auth/login). */
export async function signedIn(browser: Browser, base: string, email: string, password: string): Promise<{ context: BrowserContext; page: Page }> {
  const context = await browser.newContext({ baseURL: base, viewport: { width: 1600, height: 1000 } });
  const r = await context.request.post("/api/auth/login", { data: { email, password } });
  expect(r.status()).toBe(200);
  return { context, page: await context.newPage() };
}
