import { expect, test, type Browser, type BrowserContext, type Page } from "@playwright/test";
import { spawn, spawnSync, type ChildProcess } from "node:child_process";
import { mkdtempSync } from "node:fs";
import { createServer } from "node:net";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { editorState, openLibrary, waitForAnalysis } from "./helpers";

/**
 * Share links as capabilities, with accounts on: a server of this spec's own (BONDSTUDIO_AUTH=on,
 * a teacher and a student made with `bondstudio users add`). The teacher saves a model and makes
 * a link that expires in 7 days; the student opens it read-only, takes a copy (a model of her
 * own), and after the teacher revokes the link it opens nothing.
 */

const PASSWORD = "correct horse battery staple";
const BONDSTUDIO = "../.venv/bin/bondstudio";
let server: ChildProcess | null = null;
let base = "";

function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const s = createServer();
    s.listen(0, "127.0.0.1", () => {
      const address = s.address();
      s.close(() => (typeof address === "object" && address ? resolve(address.port) : reject(new Error("no port"))));
    });
  });
}

test.beforeAll(async () => {
  const data = mkdtempSync(join(tmpdir(), "bondstudio-e2e-shares-"));
  const env = { ...process.env, BONDSTUDIO_DATA: data, BONDSTUDIO_LOG_LEVEL: "warning" };
  for (const [email, role] of [
    ["teacher@example.org", "teacher"],
    ["ann@example.org", "student"],
  ]) {
    const made = spawnSync(BONDSTUDIO, ["users", "add", "--role", role, "--password-stdin", email], { env, input: PASSWORD + "\n", encoding: "utf8" });
    if (made.status !== 0) throw new Error(`users add ${email}: ${made.stderr}`);
  }
  const port = await freePort();
  base = `http://127.0.0.1:${port}`;
  server = spawn(BONDSTUDIO, ["serve", "--port", String(port), "--data", data], {
    env: { ...env, BONDSTUDIO_AUTH: "on", BONDSTUDIO_FRONTEND: join(process.cwd(), "dist") },
    stdio: "ignore",
  });
  for (let i = 0; i < 600; i++) {
    try {
      if ((await fetch(`${base}/api/health`)).ok) return;
    } catch {
      /* not up yet */
    }
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error("the server with accounts on did not come up");
});

test.afterAll(() => {
  server?.kill("SIGTERM");
});

/** A browser signed in as `email` (the session and CSRF cookies set by POST /api/auth/login). */
async function signedIn(browser: Browser, email: string): Promise<{ context: BrowserContext; page: Page }> {
  const context = await browser.newContext({ baseURL: base, viewport: { width: 1600, height: 1000 } });
  const r = await context.request.post("/api/auth/login", { data: { email, password: PASSWORD } });
  expect(r.status()).toBe(200);
  const page = await context.newPage();
  return { context, page };
}

test("a link the server makes opens read-only for another account, a copy is hers, a revoked link opens nothing", async ({ browser }) => {
  test.setTimeout(600_000); // two browsers and a server of its own on a busy machine
  const teacher = await signedIn(browser, "teacher@example.org");
  const t = teacher.page;
  await t.goto("/");
  await expect(t.getByTestId("palette-Se")).toBeVisible();
  await openLibrary(t, "string_tube_like");
  await t.getByTestId("action-save").click();
  await expect(t.getByTestId("message")).toContainText("Saved");
  const id = await editorState<string>(t, "(s) => s.saved.id");

  await t.getByTestId("share").click();
  const dialog = t.getByTestId("share-dialog");
  await expect(dialog.getByTestId("share-links-none")).toBeVisible();
  await dialog.getByTestId("share-expiry").selectOption({ label: "expires in 7 days" });
  await dialog.getByTestId("share-make-link").click();
  const url = await dialog.getByTestId("share-url").inputValue();
  expect(url).toMatch(/#shared=[A-Za-z0-9_-]{43}$/);
  await expect(dialog.getByTestId("share-link-row")).toHaveCount(1);
  await expect(dialog.getByTestId("share-link-row")).toContainText("open until");

  // Ann is not the owner: the model's id opens nothing for her, the link does (read-only).
  const ann = await signedIn(browser, "ann@example.org");
  expect((await ann.context.request.get(`/api/models/${id}`)).status()).toBe(404);
  const a = ann.page;
  await a.goto(url);
  await waitForAnalysis(a);
  await expect(a.getByTestId("read-only")).toBeVisible();
  expect(await editorState<string>(a, "(s) => s.doc.name")).toBe(await editorState<string>(t, "(s) => s.doc.name"));
  await a.getByTestId("take-copy").click();
  await expect(a.getByTestId("read-only")).toHaveCount(0);
  await expect.poll(() => editorState<string | null>(a, "(s) => s.saved && s.saved.id"), { timeout: 30_000 }).not.toBeNull();
  const copyId = await editorState<string>(a, "(s) => s.saved.id");
  expect(copyId).not.toBe(id);
  const hers = (await (await ann.context.request.get("/api/models")).json()) as { id: string }[];
  expect(hers.map((m) => m.id)).toEqual([copyId]);
  expect(new URL(a.url()).hash).toBe("");

  // The teacher revokes the link: opening it again is refused, saying so.
  await dialog.getByTestId("share-revoke").click();
  await expect(dialog.getByTestId("share-link-row")).toHaveAttribute("data-state", "revoked");
  await a.goto("/");
  await a.goto(url);
  await expect(a.getByTestId("message")).toContainText("revoked");
  await teacher.context.close();
  await ann.context.close();
});
