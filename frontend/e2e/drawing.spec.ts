import { expect, test, type Page } from "@playwright/test";
import { drawBond, dropElement, editorState, openFresh, selectElement, setField, waitForAnalysis } from "./helpers";

// Drawing from scratch on a laptop screen (issue #13): an unknown name offers to become a
// parameter, units come from the domain, a drop never covers an element, a double-click opens
// the inspector on the element's value, the integration method is a list.
test.use({ viewport: { width: 1280, height: 720 } });

/** A drive Se1 on a 1-junction with an inertia I1 and a damper R1, bonded and analysed. */
async function drawDrive(page: Page): Promise<void> {
  await openFresh(page);
  for (const [type, x, y] of [["Se", 60, 160], ["1", 260, 160], ["I", 260, 300], ["R", 440, 160]] as const) await dropElement(page, type, x, y);
  for (const [from, to] of [["Se1", "j1_1"], ["j1_1", "I1"], ["j1_1", "R1"]]) await drawBond(page, from, to);
  await expect(page.locator('[data-testid^="bond-b"][data-kind="integral"]')).toHaveCount(3);
  await waitForAnalysis(page);
}

/** Nothing selected: the inspector shows the model's settings. */
async function showModel(page: Page): Promise<void> {
  await page.keyboard.press("Escape");
  await expect(page.getByTestId("inspector")).toHaveAttribute("data-model", "true");
}

test("an unknown name in the Se's effort offers to create it, with a unit and a slider, and the strokes stay coloured", async ({ page }) => {
  await drawDrive(page);
  await showModel(page);
  await page.getByTestId("field-domain").selectOption("translation");
  await selectElement(page, "Se1");
  await setField(page, "param-effort", "F0");
  const offer = page.getByTestId("create-parameter");
  await expect(offer).toHaveText("create parameter F0");
  await expect(page.getByTestId("param-effort-error")).toContainText("F0");
  // causality does not depend on values: every bond keeps its stroke while F0 is unknown
  await expect(page.locator('[data-testid^="bond-b"][data-kind="integral"]')).toHaveCount(3);
  expect(await editorState<number>(page, "(s) => Object.keys(s.analysis.causality).length")).toBe(3);

  await offer.click();
  await expect(page.getByTestId("parameter-F0")).toBeVisible();
  await expect(page.getByTestId("slider-F0")).toBeVisible();
  await expect(page.getByTestId("parameter-F0")).toContainText("N"); // the effort's unit in translation
  expect(await editorState(page, "(s) => s.doc.parameters.F0")).toMatchObject({ value: 1, min: 0, max: 2, unit: "N" });
  await expect(page.getByTestId("create-parameter")).toHaveCount(0);
  await expect(page.getByTestId("param-effort-error")).toHaveCount(0);
  await expect(page.locator('[data-testid^="bond-b"][data-kind="integral"]')).toHaveCount(3);
  expect(await editorState<boolean>(page, "(s) => s.analysis.ok")).toBe(true);
});

test("choosing the rotation domain shows an I's inertance in kg·m² and its effort in N·m", async ({ page }) => {
  await drawDrive(page);
  await selectElement(page, "I1");
  await expect(page.getByTestId("param-inertance").locator("xpath=..")).toContainText("effort*time/flow"); // generic
  await showModel(page);
  await page.getByTestId("field-domain").selectOption("rotation");
  expect(await editorState<string>(page, "(s) => s.doc.domain")).toBe("rotation");
  await selectElement(page, "I1");
  await expect(page.getByTestId("param-inertance").locator("xpath=..")).toContainText("kg·m²");
  await selectElement(page, "Se1");
  await expect(page.getByTestId("param-effort").locator("xpath=..")).toContainText("N·m");
  await selectElement(page, "R1");
  await expect(page.getByTestId("param-resistance").locator("xpath=..")).toContainText("N·m·s/rad");
});

test("an element dropped on another lands beside it, not over it", async ({ page }) => {
  await openFresh(page);
  await dropElement(page, "I", 300, 200);
  await dropElement(page, "C", 300, 200);
  await dropElement(page, "R", 305, 205);
  const boxes = await Promise.all(["I1", "C1", "R1"].map((id) => page.getByTestId(`element-${id}`).boundingBox()));
  for (const [i, a] of boxes.entries()) {
    for (const b of boxes.slice(i + 1)) {
      const overlap = a!.x < b!.x + b!.width && b!.x < a!.x + a!.width && a!.y < b!.y + b!.height && b!.y < a!.y + a!.height;
      expect(overlap, `${JSON.stringify(a)} and ${JSON.stringify(b)} overlap`).toBe(false);
    }
  }
});

test("bond handles take a press 16 px across", async ({ page }) => {
  await openFresh(page);
  await dropElement(page, "C", 300, 200);
  const knob = (await page.getByTestId("connect-C1").boundingBox())!;
  const cx = knob.x + knob.width / 2;
  const cy = knob.y + knob.height / 2;
  for (const [dx, dy] of [[-8, 0], [8, 0], [0, -8], [0, 8], [0, 0]]) {
    const hit = await page.evaluate(([x, y]) => (document.elementFromPoint(x, y) as HTMLElement | null)?.closest("[data-connect-from]")?.getAttribute("data-connect-from") ?? null, [cx + dx, cy + dy]);
    expect(hit, `a press ${dx},${dy} px from the knob's centre`).toBe("C1");
  }
});

test("a double-click on an element opens the inspector with its value field focused and selected", async ({ page }) => {
  await drawDrive(page);
  await page.getByTestId("element-I1").dblclick();
  await expect(page.getByTestId("inspector")).toHaveAttribute("data-element", "I1");
  const field = page.getByTestId("param-inertance");
  await expect(field).toBeFocused();
  expect(await field.evaluate((el: HTMLInputElement) => [el.selectionStart, el.selectionEnd, el.value.length])).toEqual([0, 1, 1]);
  await page.keyboard.type("2.5");
  await page.keyboard.press("Enter");
  expect(await editorState(page, "(s) => s.doc.elements.find((e) => e.id === 'I1').parameters.inertance")).toBe(2.5);
});

test("the integration method is a list of the server's integrators", async ({ page }) => {
  await openFresh(page);
  const method = page.getByTestId("field-method");
  await expect(method).toHaveJSProperty("tagName", "SELECT");
  const options = await method.locator("option").allTextContents();
  expect(options).toEqual(expect.arrayContaining(["LSODA", "RK45", "BDF", "Radau"]));
  await method.selectOption("Radau");
  expect(await editorState<string>(page, "(s) => s.doc.simulation.method")).toBe("Radau");
});

test("a new model's end time is chosen from its time constants, and kept once the user sets it", async ({ page }) => {
  await drawDrive(page); // I1 = 1, R1 = 1: tau = I/R = 1 s
  await showModel(page);
  await expect(page.getByTestId("field-t_end")).toHaveValue("5");
  await expect(page.getByTestId("end-time-choice")).toContainText("1 s");
  await selectElement(page, "I1");
  await setField(page, "param-inertance", "4"); // tau = 4 s -> 20 s
  await showModel(page);
  await expect(page.getByTestId("field-t_end")).toHaveValue("20");
  await setField(page, "field-t_end", "3");
  await expect(page.getByTestId("end-time-choice")).toHaveCount(0);
  await selectElement(page, "R1");
  await setField(page, "param-resistance", "0.1");
  await waitForAnalysis(page);
  await showModel(page);
  await expect(page.getByTestId("field-t_end")).toHaveValue("3");
});
