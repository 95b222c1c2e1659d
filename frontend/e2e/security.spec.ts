/**
 * Script injection (issue #12): a model whose every piece of free text is a script payload is
 * opened by the three routes a stranger can send a teacher: a share link carrying the document
 * (`#doc=`), a saved model (`#model=<id>`) and the 3D view (`/viser/?session=<id>`). Its names are
 * also those a plain object answers (`__proto__`, `constructor`, `toString`...). The test fails on
 * any dialog, any console message or request from a payload, and any execution marker; the editor
 * must still draw the graph and the plots.
 */
import { expect, test, type Page } from "@playwright/test";
import { deflateRawSync } from "node:zlib";

/** Each payload sets the marker, calls home, logs and opens a dialog: any one of them is caught. */
const RUN = "window.__pwned=1;fetch('/api/pwned');console.log('pwned');alert('pwned')";
const PAYLOADS = [
  `<iframe srcdoc="<script>parent.__pwned=1;parent.fetch('/api/pwned');parent.alert('pwned')</script>"></iframe>`,
  `<img src=x onerror="${RUN}">`,
  `<svg onload="${RUN}"></svg>`,
  `<a href="javascript:${RUN}">link</a>`,
  `[link](javascript:${RUN})`,
  String.raw`\href{javascript:${RUN}}{x}`,
];
const ALL = PAYLOADS.join(" ");
/** Short enough for fields with a length limit (a model's name: 200 characters). */
const SHORT = PAYLOADS[1];

function payloadModel(): Record<string, unknown> {
  return {
    format: "bondstudio-model",
    version: 1,
    name: `Payload ${SHORT}`.slice(0, 200),
    description: ALL,
    parameters: {
      ["__proto__"]: { value: 1, unit: ALL, description: ALL, min: 0.1, max: 10 },
      hasOwnProperty: { value: 100, unit: SHORT, min: 1, max: 1000 },
      isPrototypeOf: { value: 2, unit: SHORT, min: 0, max: 50 },
      valueOf: { value: 1, unit: SHORT },
    },
    elements: [
      { id: "toString", type: "Se", label: SHORT, description: ALL, parameters: { effort: "valueOf*sin(10*t)" } },
      { id: "hasOwnProperty", type: "1", label: String.raw`\href{javascript:${RUN}}{x} ${SHORT}` },
      { id: "__proto__", type: "I", label: PAYLOADS[0], parameters: { inertance: 1 }, initial: 0 },
      { id: "constructor", type: "C", label: PAYLOADS[2], parameters: { stiffness: "hasOwnProperty" }, initial: 0 },
      { id: "valueOf", type: "R", label: PAYLOADS[3], parameters: { resistance: "isPrototypeOf" } },
    ],
    bonds: [
      { id: "__proto__b", from: "toString", to: "hasOwnProperty" },
      { id: "constructor_b", from: "hasOwnProperty", to: "__proto__" },
      { id: "toString_b", from: "hasOwnProperty", to: "constructor" },
      { id: "valueOf_b", from: "hasOwnProperty", to: "valueOf" },
    ],
    observers: [{ name: "toString", integrand: "constructor.f", unit: ALL, description: ALL }],
    outputs: {
      constructor: { expression: "constructor.e", unit: ALL, description: ALL },
      propertyIsEnumerable: { expression: "valueOf.e", unit: SHORT },
    },
    simulation: { t_end: 1, points: 51, method: "LSODA", rtol: 1e-8, atol: 1e-10 },
    plots: [
      { title: ALL, signals: ["constructor", "__proto__", "toString", "__proto__.p", "constructor.q", "hasOwnProperty", "valueOf", SHORT] },
      { title: SHORT, signals: ["toString"], figure: ALL },
    ],
    layout: { note: ALL, title: ALL, elements: {} },
    scene: {
      links: [
        {
          id: "link1",
          label: ALL,
          joint: { axis: [0, 0, 1], angle: "toString", label: ALL },
          shapes: [{ kind: "box", size: [0.1, 0.02, 0.02], center: [0.05, 0, 0] }],
        },
      ],
      readouts: ["toString", "constructor"],
    },
  };
}

interface Watch {
  hits: string[];
}

/** Fail on dialogs, on the payloads' console messages and requests, and on page errors. */
async function watch(page: Page): Promise<Watch> {
  const w: Watch = { hits: [] };
  page.on("dialog", (d) => {
    w.hits.push(`dialog: ${d.message()}`);
    void d.dismiss();
  });
  page.on("console", (m) => {
    if (/pwned/i.test(m.text())) w.hits.push(`console: ${m.text()}`);
  });
  page.on("pageerror", (e) => {
    if (/pwned/i.test(e.message)) w.hits.push(`page error: ${e.message}`);
  });
  await page.context().route("**/api/pwned**", (route) => {
    w.hits.push(`request: ${route.request().url()}`);
    void route.fulfill({ status: 204 });
  });
  return w;
}

/** No payload ran in the page or in any of its frames. */
async function assertClean(page: Page, w: Watch): Promise<void> {
  await page.waitForTimeout(1500); // an onerror or a srcdoc frame runs within a frame or two
  for (const frame of page.frames()) {
    const marker = await frame.evaluate(() => (window as unknown as { __pwned?: unknown }).__pwned).catch(() => undefined);
    expect(marker, `window.__pwned in ${frame.url()}`).toBeUndefined();
  }
  expect(w.hits).toEqual([]);
}

/** The editor drew the model: its five elements and the plots with their series. */
async function assertEditorRenders(page: Page): Promise<void> {
  for (const id of ["toString", "hasOwnProperty", "__proto__", "constructor", "valueOf"]) await expect(page.getByTestId(`element-${id}`)).toBeVisible({ timeout: 60_000 });
  // Generous: on a loaded machine the first analysis and run of a fresh server take a while.
  await expect(page.getByTestId("diagnostics")).toHaveAttribute("data-status", "ok", { timeout: 60_000 });
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok", { timeout: 60_000 });
  await expect(page.getByTestId("chart-0")).toHaveAttribute("data-signals", "constructor,toString,__proto__.p,constructor.q");
  await expect(page.getByTestId("chart-1")).toHaveAttribute("data-signals", "toString");
  // The text shows as text.
  await expect(page.getByTestId("plots")).toContainText("<img src=x onerror=");
  const injected = "#root img, #root iframe:not([data-testid=view3d-frame]), #root [onload], #root [onerror], #root [srcdoc], #root a[href^='javascript']";
  expect(await page.locator(injected).evaluateAll((els) => els.map((e) => e.outerHTML.slice(0, 200)))).toEqual([]);
}

test.describe.configure({ timeout: 180_000 });

function docFragment(model: Record<string, unknown>): string {
  return deflateRawSync(Buffer.from(JSON.stringify(model))).toString("base64url");
}

test("a share link carrying a payload model runs no script and still shows the model", async ({ page }) => {
  const w = await watch(page);
  await page.goto(`/#doc=${docFragment(payloadModel())}`);
  await assertEditorRenders(page);
  await expect(page.getByTestId("read-only")).toBeVisible();
  await page.getByTestId("element-hasOwnProperty").click();
  await page.getByTestId("element-__proto__").click();
  await assertClean(page, w);
});

test("a saved payload model opened by its link runs no script", async ({ page, request }) => {
  const w = await watch(page);
  const saved = await request.post("/api/models", { data: { model: payloadModel() } });
  expect(saved.status(), await saved.text()).toBe(201);
  const { id } = (await saved.json()) as { id: string };
  await page.goto(`/#model=${encodeURIComponent(id)}`);
  await assertEditorRenders(page);
  await page.getByTestId("element-constructor").click();
  await assertClean(page, w);
});

test("the 3D view of a payload model runs no script", async ({ page, request }) => {
  const w = await watch(page);
  const session = `sec${Date.now()}`;
  const shown = await request.post(`/api/viewer/${session}/result`, { data: { model: payloadModel() } });
  expect(shown.status(), await shown.text()).toBe(200);
  await page.goto(`/viser/?session=${encodeURIComponent(session)}`);
  await expect(page.locator("canvas").first()).toBeAttached({ timeout: 60_000 }); // viser's scene is up
  await page.waitForTimeout(5000); // viser connects over its socket and builds its panel
  await assertClean(page, w);
});
