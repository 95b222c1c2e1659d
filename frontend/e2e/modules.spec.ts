import { expect, test, type Page } from "@playwright/test";
import { dropElement, editorState, keepScreenshot, openFresh, openLibrary, presenting, waitForAnalysis } from "./helpers";

/** Where the line of a bond starts and ends on the screen (its path's ends, through the SVG transform). */
async function bondEnds(page: Page, bond: string): Promise<{ start: { x: number; y: number }; end: { x: number; y: number } }> {
  return page.getByTestId(`bond-${bond}`).evaluate((g) => {
    // the drawn line (a vector bond's first of its two lines, one line width off its middle)
    const path = g.querySelector("path.bs-bond-line") as SVGPathElement;
    const m = path.getScreenCTM()!;
    const at = (l: number) => {
      const p = path.getPointAtLength(l);
      return { x: m.a * p.x + m.c * p.y + m.e, y: m.b * p.x + m.d * p.y + m.f };
    };
    return { start: at(0), end: at(path.getTotalLength()) };
  });
}

async function centreOf(page: Page, testid: string) {
  const b = (await page.getByTestId(testid).boundingBox())!;
  return { x: b.x + b.width / 2, y: b.y + b.height / 2, box: b };
}

const outerViewport = (page: Page) => page.getByTestId("canvas").locator(".react-flow__viewport").first().getAttribute("style");

test("the two-link finger: link1 is a block with its ports, c3 meets it at O2, and it opens to its inner graph", async ({ page }) => {
  await openFresh(page);
  await openLibrary(page, "two_link_finger");
  const link1 = page.getByTestId("element-link1");
  await expect(link1).toHaveAttribute("data-module", "true");
  await expect(link1).toContainText("link1");
  await expect(link1).toContainText("RigidBody");
  for (const port of ["O1", "O2", "omega", "com"]) await expect(page.getByTestId(`port-link1-${port}`)).toContainText(port);
  await expect(page.getByTestId("port-j1-wb")).toBeVisible();

  // c3 leaves link1 from its O2 port: the line starts just outside the port marker on the block's
  // border (where its causal stroke shows), not at the block's centre; c1 ends at O1. It stops at
  // a square around the port point, BOND_WIDTHS.editor.port = 26 across for a 17-wide marker.
  await page.waitForTimeout(300); // let the canvas settle after fitting the view
  const o2 = await centreOf(page, "port-marker-link1-O2");
  const block = await centreOf(page, "element-link1");
  const c3 = await bondEnds(page, "c3");
  const near = (p: { x: number; y: number }, q: { x: number; y: number }) => Math.hypot(p.x - q.x, p.y - q.y);
  const clear = ((o2.box.width * 26) / 17 / 2) * Math.SQRT2 + 6; // the clearance square's corner on screen, and a vector line's offset
  expect(near(c3.start, o2)).toBeLessThan(clear);
  expect(near(c3.start, o2)).toBeGreaterThan(o2.box.width / 2); // outside the marker
  expect(near(c3.start, block)).toBeGreaterThan(Math.min(block.box.width, block.box.height) / 2 - 4);
  const edge = Math.min(Math.abs(c3.start.x - block.box.x), Math.abs(c3.start.x - (block.box.x + block.box.width)),
    Math.abs(c3.start.y - block.box.y), Math.abs(c3.start.y - (block.box.y + block.box.height)));
  expect(edge).toBeLessThan(clear); // at the block's border
  const o1 = await centreOf(page, "port-marker-link1-O1");
  expect(near((await bondEnds(page, "c1")).end, o1)).toBeLessThan(clear);
  expect(near((await bondEnds(page, "c1")).end, o1)).toBeGreaterThan(o1.box.width / 2);
  await keepScreenshot(page, "modules-finger.png");

  // The inspector shows the body's parameters from the library and its points.
  await link1.click();
  await expect(page.getByTestId("inspector")).toHaveAttribute("data-element", "link1");
  await expect(page.getByTestId("param-mass")).toHaveValue("m1");
  await expect(page.getByTestId("point-O2-x")).toHaveValue("L1/2");
  await expect(page.getByTestId("module-port-omega")).toContainText("c2 in from j1; c4 out to j2");

  // Double-click opens the inner graph: the elements the endpoint returns, the ports, the breadcrumb.
  const model = await page.request.get("/api/library/two_link_finger").then((r) => r.json());
  const inner = await page.request.post("/api/modules/inner", { data: { model, element: "link1" } }).then((r) => r.json());
  expect(inner.elements.length).toBeGreaterThan(10);
  const viewport = await outerViewport(page);
  await link1.dblclick();
  const view = page.getByTestId("module-view");
  await expect(view).toHaveAttribute("data-status", "ok");
  await expect(page.getByTestId("breadcrumb")).toContainText("Two-link finger");
  await expect(page.getByTestId("breadcrumb")).toContainText("link1 (RigidBody)");
  for (const e of inner.elements as { id: string }[]) await expect(view.getByTestId(`inner-element-${e.id}`)).toBeVisible();
  for (const p of ["O1", "O2", "omega", "com"]) await expect(view.getByTestId(`inner-port-${p}`)).toBeVisible();
  await expect(view.getByTestId("inner-wire-O2")).toHaveCount(1);
  // strokes where the analysis placed them: I: [m] in integral causality, stroke at the I
  expect(inner.causality.bM).toBe("to");
  await expect(view.getByTestId("inner-bond-bM")).toHaveAttribute("data-causality", "to");
  await expect(view.getByTestId("inner-stroke-bM")).toBeVisible();
  await expect(view.getByTestId("inner-bond-bJx")).toContainText("(w_x)");
  // a click on an inner element says what it is
  await view.getByTestId("inner-element-M").click();
  await expect(page.getByTestId("module-info")).toContainText("link1__M");
  await keepScreenshot(page, "modules-link1.png");

  // Nothing inside changes the document.
  const before = await editorState<string>(page, "(s) => JSON.stringify(s.doc)");
  await page.keyboard.press("Delete");
  await page.keyboard.press("Control+z");
  expect(await editorState<string>(page, "(s) => JSON.stringify(s.doc)")).toBe(before);

  // Escape goes back to the model, its viewport as it was, link1 selected.
  await page.keyboard.press("Escape");
  await expect(view).toHaveCount(0);
  await expect(link1).toBeVisible();
  expect(await outerViewport(page)).toBe(viewport);
  await expect(page.getByTestId("inspector")).toHaveAttribute("data-element", "link1");

  // The keyboard path (O) and the inspector's button open it too; the breadcrumb goes back.
  await page.keyboard.press("o");
  await expect(page.getByTestId("module-view")).toHaveAttribute("data-path", "link1");
  await page.getByTestId("crumb-0").click();
  await expect(page.getByTestId("module-view")).toHaveCount(0);
  await page.getByTestId("element-j1").click();
  await page.getByTestId("open-module").click();
  await expect(page.getByTestId("breadcrumb")).toContainText("j1 (CompliantJoint)");
  await expect(page.getByTestId("inner-port-wb")).toBeVisible();
  await page.keyboard.press("Escape");
  await expect(page.getByTestId("module-view")).toHaveCount(0);
});

test("a RigidBody dropped from the palette gets its points as ports; an Se bonded to one is analysed", async ({ page }) => {
  await openFresh(page);
  await expect(page.getByTestId("palette-modules")).toContainText("Modules");
  await expect(page.getByTestId("palette-modules").getByTestId("palette-RigidBody")).toBeVisible();
  await dropElement(page, "RigidBody", 520, 260);
  const body = page.getByTestId("element-RigidBody1");
  await expect(body).toHaveAttribute("data-module", "true");
  const points = await editorState<Record<string, number[]>>(page, "(s) => s.doc.elements[0].points");
  const names = Object.keys(points);
  expect(names).toHaveLength(2);
  for (const p of [...names, "omega", "com"]) await expect(page.getByTestId(`port-RigidBody1-${p}`)).toBeVisible();

  // An Se to the left, bonded by dragging from its knob onto the body's first point.
  await dropElement(page, "Se", 200, 260);
  const knob = (await page.getByTestId("connect-Se1").boundingBox())!;
  const port = (await page.getByTestId(`port-marker-RigidBody1-${names[0]}`).boundingBox())!;
  await page.mouse.move(knob.x + knob.width / 2, knob.y + knob.height / 2);
  await page.mouse.down();
  await page.mouse.move(port.x + port.width / 2, port.y + port.height / 2, { steps: 8 });
  await page.mouse.up();
  await expect(page.getByTestId("bond-b1")).toBeVisible();
  expect(await editorState(page, "(s) => s.doc.bonds[0]")).toEqual({ id: "b1", from: "Se1", to: "RigidBody1", to_port: names[0], dimension: 3 });
  expect(await editorState(page, "(s) => s.doc.version")).toBe(2);

  // The analysis comes back ok (or with diagnostics naming the element); the bond has its stroke.
  await waitForAnalysis(page);
  const analysis = await editorState<{ ok: boolean; causality: Record<string, string>; diagnostics: { elements?: string[] }[] }>(page, "(s) => s.analysis");
  if (analysis.ok) {
    expect(analysis.causality.b1).toBe("to");
    await expect(page.getByTestId("bond-b1")).toHaveAttribute("data-causality", "to");
  } else {
    expect(analysis.diagnostics.some((d) => (d.elements ?? []).some((e) => e === "RigidBody1" || e.startsWith("RigidBody1__")))).toBe(true);
  }

  // Adding a point in the inspector adds a port to the block.
  await body.click();
  await page.getByTestId("add-point").click();
  await expect(page.getByTestId("port-RigidBody1-P3")).toBeVisible();
  // A second bond from the knob of an Sf, with no port named, takes the first free port.
  await dropElement(page, "Sf", 850, 260);
  const knob2 = (await page.getByTestId("connect-Sf1").boundingBox())!;
  const target = (await body.boundingBox())!;
  await page.mouse.move(knob2.x + knob2.width / 2, knob2.y + knob2.height / 2);
  await page.mouse.down();
  await page.mouse.move(target.x + target.width / 2, target.y + target.height / 2, { steps: 8 });
  await page.mouse.up();
  await expect(page.getByTestId("bond-b2")).toBeVisible();
  expect(await editorState(page, "(s) => s.doc.bonds[1]")).toMatchObject({ from: "Sf1", to: "RigidBody1", to_port: names[1], dimension: 3 });
});

test("in presenter mode a module opens inside the graph's panel, and Esc comes back", async ({ page }) => {
  await presenting(page);
  await openLibrary(page, "two_link_finger");
  await page.getByTestId("element-link1").dblclick();
  const panel = page.getByTestId("panel-graph");
  await expect(panel.getByTestId("module-view")).toHaveAttribute("data-status", "ok");
  await expect(panel.getByTestId("inner-port-O2")).toBeVisible();
  // the view stays inside the graph's panel
  const p = (await panel.boundingBox())!;
  const v = (await panel.getByTestId("module-view").boundingBox())!;
  expect(v.x).toBeGreaterThanOrEqual(p.x - 1);
  expect(v.x + v.width).toBeLessThanOrEqual(p.x + p.width + 1);
  await page.keyboard.press("Escape");
  await expect(page.getByTestId("module-view")).toHaveCount(0);
  await expect(page.getByTestId("element-link1")).toBeVisible();
});
