import { expect, test, type Locator, type Page } from "@playwright/test";
import { editorState, keepScreenshot, openFresh, openLibrary, presenting } from "./helpers";

type Box = { x: number; y: number; width: number; height: number };

const box = async (l: Locator): Promise<Box> => {
  const b = await l.boundingBox();
  if (!b) throw new Error("not on the page");
  return b;
};
const overlap = (a: Box, b: Box) => a.x < b.x + b.width - 1 && b.x < a.x + a.width - 1 && a.y < b.y + b.height - 1 && b.y < a.y + a.height - 1;
const inside = (a: Box, outer: Box, slack = 2) =>
  a.x >= outer.x - slack && a.y >= outer.y - slack && a.x + a.width <= outer.x + outer.width + slack && a.y + a.height <= outer.y + outer.height + slack;

/** Every element of the graph lies inside `area` (the view was fitted to it). */
async function graphInside(page: Page, area: Locator): Promise<void> {
  const outer = await box(area);
  const ids = await editorState<string[]>(page, "(s) => s.doc.elements.map((e) => e.id)");
  for (const id of ids) expect(inside(await box(page.getByTestId(`element-${id}`)), outer), `element ${id} inside the graph's panel`).toBe(true);
}


// WebGL in headless Chromium (the 3D view): software rendering through SwiftShader.
test.use({
  launchOptions: {
    executablePath: process.env.CHROMIUM_PATH ?? "/usr/bin/chromium",
    args: ["--no-sandbox", "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run",
      "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"],
  },
});

test("the library tour shows each model's description and the paper's figures; Open and run opens it ready", async ({ page, request }) => {
  await openFresh(page);
  const library = (await (await request.get("/api/library")).json()) as { name: string; description: string }[];
  await page.getByTestId("tour-button").click();
  await expect(page.getByTestId("tour")).toHaveAttribute("data-model", library[0].name);
  await expect(page.getByTestId("tour-description")).toHaveText(library[0].description);
  // Walk to the unlike string-tube model: its plots reproduce Figs. 8, 9 and 11.
  const at = library.findIndex((m) => m.name === "string_tube_unlike");
  for (let i = 0; i < at; i++) await page.getByTestId("tour-next").click();
  await expect(page.getByTestId("tour")).toHaveAttribute("data-model", "string_tube_unlike");
  const doc = await (await request.get("/api/library/string_tube_unlike")).json();
  const figures = [...new Set((doc.plots as { figure?: string }[]).map((p) => p.figure).filter(Boolean))];
  await expect(page.getByTestId("tour-figure")).toHaveCount(figures.length);
  for (const f of figures) await expect(page.locator(`[data-testid="tour-figure"][data-figure="${f}"]`)).toBeVisible();
  await keepScreenshot(page, "tour.png");
  await page.getByTestId("tour-open").click();
  await expect(page.getByTestId("tour")).toHaveCount(0);
  await expect(page.getByTestId("doc-name")).toContainText(doc.name);
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok", { timeout: 30_000 });
});

test("presenter mode: larger fonts and thicker bonds, kept across a reload", async ({ page }) => {
  await openFresh(page);
  await page.getByTestId("open").click();
  await page.getByTestId("library-string_tube_unlike").click();
  const line = page.getByTestId("bond-b4").locator("path").nth(1);
  const before = await line.evaluate((p) => parseFloat(getComputedStyle(p).strokeWidth));
  const font = await page.getByTestId("element-JA").evaluate((e) => parseFloat(getComputedStyle(e).fontSize));
  await page.getByTestId("presenter").click();
  await expect(page.getByTestId("presenter")).toHaveAttribute("aria-pressed", "true");
  expect(await line.evaluate((p) => parseFloat(getComputedStyle(p).strokeWidth))).toBeGreaterThan(before);
  expect(await page.getByTestId("element-JA").evaluate((e) => parseFloat(getComputedStyle(e).fontSize))).toBeGreaterThan(font);
  await page.getByTestId("action-fit-view").click();
  await keepScreenshot(page, "presenter.png");
  await page.reload();
  await expect(page.getByTestId("presenter")).toHaveAttribute("aria-pressed", "true");
  await expect(page.getByTestId("presenter-layout")).toBeVisible();
  await expect(page.getByTestId("element-JA")).toBeVisible(); // the draft, in presenter mode
  await page.getByTestId("presenter").click();
  await expect(page.getByTestId("presenter")).toHaveAttribute("aria-pressed", "false");
});

for (const [width, height] of [[1920, 1080], [1280, 720]]) {
  test(`presenter mode at ${width}x${height}: graph, equations, plots and 3D view side by side, no page scroll, sliders at hand`, async ({ page }) => {
    await page.setViewportSize({ width, height });
    await presenting(page);
    await page.getByTestId("open").click();
    await page.getByTestId("library-string_tube_unlike").click();
    await expect(page.getByTestId("diagnostics")).toHaveAttribute("data-status", "ok");
    await page.getByTestId("run").click();
    await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok", { timeout: 30_000 });

    // The four panels are all on screen and none covers another; the sliders' strip too.
    const names = ["panel-graph", "panel-equations", "panel-plots", "panel-3d", "panel-sliders"];
    const screen = { x: 0, y: 0, width, height };
    const boxes: Record<string, Box> = {};
    for (const n of names) {
      await expect(page.getByTestId(n)).toBeVisible();
      boxes[n] = await box(page.getByTestId(n));
      expect(inside(boxes[n], screen, 0), `${n} on screen`).toBe(true);
      expect(boxes[n].width * boxes[n].height, `${n} has room`).toBeGreaterThan(n === "panel-sliders" ? 10_000 : 0.08 * width * height);
    }
    for (let i = 0; i < names.length; i++) {
      for (let j = i + 1; j < names.length; j++) expect(overlap(boxes[names[i]], boxes[names[j]]), `${names[i]} and ${names[j]} apart`).toBe(false);
    }
    // The page itself does not scroll.
    const page_ = await page.evaluate(() => ({ h: document.documentElement.scrollHeight, w: document.documentElement.scrollWidth }));
    expect(page_.h).toBeLessThanOrEqual(height);
    expect(page_.w).toBeLessThanOrEqual(width);
    // No palette, no editing chrome; presenting is one click away.
    await expect(page.getByTestId("palette-Se")).toHaveCount(0);
    await expect(page.getByTestId("side-panel")).toHaveCount(0);
    for (const id of ["action-undo", "action-delete", "action-save", "new"]) await expect(page.getByTestId(id)).toBeHidden();
    await expect(page.getByTestId("presenter")).toBeVisible();

    // The graph is fitted to its panel.
    await expect.poll(async () => {
      try {
        await graphInside(page, page.getByTestId("panel-graph"));
        return true;
      } catch {
        return false;
      }
    }).toBe(true);
    // The state equations, typeset; long ones scroll inside their panel, not the page.
    const eqs = await editorState<number>(page, "(s) => s.analysis.equations.length");
    await expect(page.getByTestId("panel-equations").locator('[data-testid^="equation-"] .katex')).toHaveCount(eqs);
    const firstEq = await box(page.getByTestId("panel-equations").locator(".katex").first());
    expect(inside(firstEq, boxes["panel-equations"])).toBe(true);
    expect(["auto", "scroll"]).toContain(await page.getByTestId("panel-equations").evaluate((e) => getComputedStyle(e).overflowY));
    // The plots: the first chart whole, with its axes and legend, in its panel, and tall enough to read.
    const chart = page.getByTestId("chart-0");
    const canvas = await box(chart.locator("canvas"));
    expect(canvas.height).toBeGreaterThanOrEqual(0.09 * height);
    expect(inside(canvas, boxes["panel-plots"])).toBe(true);
    expect(inside(await box(chart.locator(".u-legend")), boxes["panel-plots"])).toBe(true);
    await expect(chart.locator(".u-legend")).toContainText("thetaA");
    // The 3D view fills its panel.
    const frame = await box(page.getByTestId("view3d-frame"));
    expect(inside(frame, boxes["panel-3d"])).toBe(true);
    expect(frame.height).toBeGreaterThan(0.6 * boxes["panel-3d"].height);
    // Every slider can be reached (the strip scrolls inside itself if need be).
    const ranged = await editorState<string[]>(page, "(s) => Object.entries(s.doc.parameters).filter(([, p]) => typeof p.min === 'number' && typeof p.max === 'number').map(([n]) => n)");
    expect(ranged.length).toBeGreaterThan(5);
    const last = page.getByTestId(`slider-${ranged[ranged.length - 1]}`);
    await last.scrollIntoViewIfNeeded();
    expect(inside(await box(last), boxes["panel-sliders"])).toBe(true);
    await page.waitForTimeout(1500); // let the 3D view draw
    await keepScreenshot(page, `presenter-${width}x${height}.png`);

    // Tuning live from the strip re-plots.
    const tensions = page.getByTestId("chart-2");
    const before = await tensions.getAttribute("data-checksum");
    const tau0 = await box(page.getByTestId("slider-tau0"));
    await page.mouse.click(tau0.x + tau0.width * 0.8, tau0.y + tau0.height / 2);
    await expect(tensions).not.toHaveAttribute("data-checksum", before!);

    // Leaving presenter mode brings the editor back, the graph fitted to its canvas.
    await page.getByTestId("presenter").click();
    await expect(page.getByTestId("presenter-layout")).toHaveCount(0);
    await expect(page.getByTestId("palette-Se")).toBeVisible();
    await expect(page.getByTestId("side-panel")).toBeVisible();
    await expect.poll(async () => {
      try {
        await graphInside(page, page.getByTestId("canvas"));
        return true;
      } catch {
        return false;
      }
    }).toBe(true);
  });
}

test("a model without a 3D scene gives the 3D view's room to the plots", async ({ page }) => {
  await page.setViewportSize({ width: 1280, height: 720 });
  await presenting(page);
  await page.getByTestId("open").click();
  await page.getByTestId("library-active_prosthesis").click();
  await expect(page.getByTestId("diagnostics")).toHaveAttribute("data-status", "ok");
  expect(await editorState<boolean>(page, "(s) => !s.doc.scene")).toBe(true);
  await expect(page.getByTestId("panel-3d")).toHaveCount(0);
  const plots = await box(page.getByTestId("panel-plots"));
  const graph = await box(page.getByTestId("panel-graph"));
  const equations = await box(page.getByTestId("panel-equations"));
  expect(plots.width).toBeGreaterThan(graph.width + equations.width - 2);
});

test("presenter mode draws a vector bond's two lines as two lines, apart by at least their width", async ({ page }) => {
  await page.setViewportSize({ width: 1920, height: 1080 });
  await openFresh(page);
  await openLibrary(page, "two_link_finger");
  /** The two lines of a vector bond: their stroke width and the gap between them (flow units). */
  const lines = (bond: string) =>
    page.getByTestId(`bond-${bond}`).evaluate((g) => {
      const paths = [...g.querySelectorAll("path.bs-bond-line")] as SVGPathElement[];
      const seg = (p: SVGPathElement) => p.getAttribute("d")!.match(/-?[\d.]+/g)!.map(Number);
      if (paths.length !== 2) return { count: paths.length, width: 0, gap: 0 };
      const [x1, y1, x2, y2] = seg(paths[0]);
      const [u1, v1] = seg(paths[1]);
      const apart = Math.abs((x2 - x1) * (v1 - y1) - (y2 - y1) * (u1 - x1)) / Math.hypot(x2 - x1, y2 - y1);
      const width = parseFloat(getComputedStyle(paths[0]).strokeWidth);
      return { count: 2, width, gap: apart - width };
    });
  const editor = await lines("c2");
  expect(editor.count).toBe(2);
  expect(editor.gap).toBeGreaterThanOrEqual(editor.width - 0.05);
  await page.getByTestId("presenter").click();
  await expect(page.getByTestId("presenter-layout")).toBeVisible();
  await expect.poll(async () => (await lines("c2")).width).toBeGreaterThan(editor.width);
  const shown = await lines("c2");
  expect(shown.count).toBe(2);
  expect(shown.gap).toBeGreaterThanOrEqual(shown.width - 0.05);
  expect(shown.gap).toBeGreaterThan(editor.gap);
  // On screen (after fitting, zoomed out) the gap is still there in pixels.
  const zoom = await page.locator(".react-flow__viewport").evaluate((v) => new DOMMatrix(getComputedStyle(v).transform).a);
  expect(shown.gap * zoom).toBeGreaterThan(1.5);
  await page.getByTestId("run").click();
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok", { timeout: 30_000 });
  await page.waitForTimeout(1500);
  await keepScreenshot(page, "presenter-two-link-finger.png");
  await page.getByTestId("panel-graph").screenshot({ path: "test-results/screens/presenter-vector-bonds.png" });
});
