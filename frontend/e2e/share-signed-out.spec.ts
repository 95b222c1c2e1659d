import { expect, test } from "@playwright/test";
import { dragSlider, editorState, keepScreenshot, openLibrary, waitForAnalysis } from "./helpers";
import { signedIn, startAccountsServer, type AccountsServer } from "./accountsServer";

/**
 * A share link for someone with no account (#19), on a server with accounts on: the teacher
 * saves a model and makes a link; a fresh browser that never signed in opens it and sees the
 * model read-only, with no sign-in page: the bond graph with its causal strokes, the equations
 * and a plot; the 3D view of its scene; a slider pull re-plots over the live channel (the link's
 * token is its pass: backend api/share_pass.py; the 3D view's iframe and socket get it in a cookie,
 * never in an address). Save saves nothing, Take a copy says a copy needs an account, and
 * the server holds no model of theirs.
 */

// WebGL in headless Chromium for the 3D view: software rendering through SwiftShader (as view3d.spec.ts).
test.use({
  launchOptions: {
    executablePath: process.env.CHROMIUM_PATH ?? "/usr/bin/chromium",
    args: ["--no-sandbox", "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run",
      "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"],
  },
});

const PASSWORD = "correct horse battery staple";
let server: AccountsServer | undefined;
let base = "";

test.beforeAll(async () => {
  server = await startAccountsServer("share-signed-out", [{ email: "teacher@example.org", password: PASSWORD, role: "teacher" }], { viewer: true });
  base = server.url;
});

test.afterAll(() => server?.stop());


test("a signed-out browser opens a share link read-only: graph, equations, a plot, a slider; it cannot save", async ({ browser }) => {
  test.setTimeout(600_000); // two browsers and a server of its own on a busy machine
  const teacher = await signedIn(browser, base, "teacher@example.org", PASSWORD);
  const t = teacher.page;
  await t.goto("/");
  await expect(t.getByTestId("palette-Se")).toBeVisible();
  await openLibrary(t, "string_tube_like");
  await t.getByTestId("action-save").click();
  await expect(t.getByTestId("message")).toContainText("Saved");
  await t.getByTestId("share").click();
  const dialog = t.getByTestId("share-dialog");
  await dialog.getByTestId("share-make-link").click();
  const url = await dialog.getByTestId("share-url").inputValue();
  expect(url).toMatch(/#shared=[A-Za-z0-9_-]{43}$/);
  const name = await editorState<string>(t, "(s) => s.doc.name");

  // A fresh browser, never signed in.
  const context = await browser.newContext({ baseURL: base, viewport: { width: 1600, height: 1000 } });
  const page = await context.newPage();
  expect((await (await context.request.get("/api/auth/me")).json()).user).toBeNull();
  const sockets: string[] = [];
  page.on("websocket", (ws) => sockets.push(ws.url()));
  const addresses: string[] = [];
  page.on("request", (r) => addresses.push(r.url()));
  await page.goto(url);
  await expect(page.getByTestId("sign-in")).toHaveCount(0);
  await expect(page.getByTestId("read-only")).toBeVisible();
  await expect(page.getByTestId("account-sign-in")).toBeVisible();
  await waitForAnalysis(page);
  expect(await editorState<string>(page, "(s) => s.doc.name")).toBe(name);

  // The bond graph with its causality, and the equations.
  const bonds = await editorState<number>(page, "(s) => s.doc.bonds.length");
  expect(bonds).toBeGreaterThan(5);
  expect(await editorState<number>(page, "(s) => Object.keys(s.analysis.causality).length")).toBe(bonds);
  expect(await editorState<boolean>(page, "(s) => s.analysis.ok")).toBe(true);
  await expect(page.getByTestId(`bond-${await editorState<string>(page, "(s) => s.doc.bonds[0].id")}`)).toBeVisible();
  await expect(page.getByTestId("equations").locator(".katex").first()).toBeVisible();

  // It runs by itself: a plot.
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok");
  const chart = page.getByTestId("chart-0");
  await expect(chart.locator("canvas").first()).toBeVisible();
  const before = await chart.getAttribute("data-checksum");
  expect(before).toBeTruthy();

  // The 3D view of its scene: no error in the pane; viser's page connects on the pass and shows the run.
  const view = page.getByTestId("view3d");
  await expect(view).toBeVisible();
  const frame = page.frameLocator('[data-testid="view3d-frame"]');
  await frame.getByText("Connected").click({ timeout: 60_000 }); // (its panel comes folded: opened, then folded again)
  await expect(frame.getByText(/thetaA = /)).toBeVisible({ timeout: 60_000 });
  await frame.getByText("Connected").click();
  await expect(page.getByTestId("view3d-play")).toBeVisible();
  await expect(view.locator(".bs-error")).toHaveCount(0);
  expect(sockets.some((u) => new URL(u).pathname === "/viser")).toBe(true);

  // A slider pull re-plots, over the live channel.
  const tau0 = await editorState<number>(page, "(s) => s.doc.parameters.tau0.value");
  await dragSlider(page, "slider-tau0");
  expect(await editorState<number>(page, "(s) => s.doc.parameters.tau0.value")).not.toBe(tau0);
  await expect(chart).not.toHaveAttribute("data-checksum", before!, { timeout: 30_000 });
  expect(sockets.some((u) => u.endsWith("/api/live"))).toBe(true);
  const live = await page.evaluate(() => {
    const sync = (window as unknown as { bondstudio: { sync: { live: { counts: { model: number; parameters: number } } | null } } }).bondstudio.sync;
    return sync.live ? sync.live.counts : null;
  });
  expect(live).not.toBeNull();
  expect(live!.model + live!.parameters).toBeGreaterThan(0);

  // It cannot save: no Save button, Ctrl+S says so, Take a copy says a copy needs an account, the server agrees.
  await expect(page.getByTestId("action-save")).toBeHidden();
  await page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur()); // (off the slider)
  await page.keyboard.press("Control+s");
  await expect(page.getByTestId("message")).toContainText("read-only");
  await page.getByTestId("take-copy").click();
  await expect(page.getByTestId("copy-needs-sign-in")).toContainText("sign in first");
  await expect(page.getByTestId("copy-download")).toBeVisible();
  await page.getByTestId("copy-needs-sign-in").getByRole("button", { name: "Close" }).click();
  await expect(page.getByTestId("read-only")).toBeVisible();
  const token = new URL(url).hash.replace("#shared=", "");
  // the 3D view still shows the run, and the pass was in no address the browser asked for (so in no
  // access log): only the link's own read, GET /api/shared/<token>, names it
  await expect(view.locator(".bs-error")).toHaveCount(0);
  expect(addresses.filter((a) => new URL(a).pathname.startsWith("/viser")).length).toBeGreaterThan(3);
  const named = [...addresses, ...sockets].filter((a) => a.includes(token));
  expect(named.length).toBeGreaterThan(0);
  expect(named.filter((a) => new URL(a).pathname !== `/api/shared/${token}`)).toEqual([]);
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.waitForTimeout(2500); // (let WebGL draw at the new size)
  await keepScreenshot(page, "share-signed-out-3d.png");
  const write = await context.request.post("/api/models", { data: { model: {}, name: "by a link" }, headers: { "X-BondStudio-Share": token } });
  expect(write.status()).toBe(401);
  const theirs = (await (await teacher.context.request.get("/api/models")).json()) as { name: string }[];
  expect(theirs.map((m) => m.name)).toEqual([name]);
  await context.close();
  await teacher.context.close();
});
