import { expect, test } from "@playwright/test";
import { drawBond, dropElement, editorState, openFresh, setField, waitForAnalysis } from "./helpers";

// What must survive a round trip: the graph, its values and its layout (defaults such as an empty
// description, which the server writes out, do not count).
const GRAPH = `(s) => ({
  elements: s.doc.elements.map((e) => ({ id: e.id, type: e.type, label: e.label ?? null, parameters: e.parameters ?? {}, initial: e.initial ?? null })),
  bonds: s.doc.bonds.map((b) => ({ id: b.id, from: b.from, to: b.to, from_port: b.from_port ?? null, to_port: b.to_port ?? null, dimension: b.dimension ?? 1 })),
  layout: s.doc.layout.elements,
  name: s.doc.name,
})`;

test("save to the server, reload the page, find the model intact; a second save is a new revision", async ({ page }) => {
  await openFresh(page);
  await dropElement(page, "Se", 100, 150);
  await dropElement(page, "1", 300, 150);
  await dropElement(page, "I", 500, 150);
  await drawBond(page, "Se1", "j1_1");
  await drawBond(page, "j1_1", "I1");
  await page.getByTestId("canvas").click({ position: { x: 800, y: 400 } });
  await setField(page, "field-model-name", "Mass pushed by a force");
  await waitForAnalysis(page);
  await expect(page.getByTestId("dirty")).toBeVisible();

  await page.getByTestId("action-save").click();
  await expect(page.getByTestId("message")).toContainText("revision 1");
  await expect(page.getByTestId("dirty")).toHaveCount(0);
  const saved = await editorState<{ id: string; revision: number }>(page, "(s) => s.saved");
  const docBefore = await editorState<unknown>(page, GRAPH);

  await page.reload();
  await expect(page.getByTestId("doc-name")).toContainText("Mass pushed by a force");
  await expect(page.getByTestId("element-I1")).toBeVisible();
  await expect(page.getByTestId("dirty")).toHaveCount(0);
  expect(await editorState<unknown>(page, GRAPH)).toEqual(docBefore);

  // Opened from the server in a clean browser, it is the same model.
  await page.evaluate(() => window.localStorage.clear());
  await page.reload();
  await page.getByTestId("open").click();
  await page.getByTestId(`saved-${saved.id}`).click();
  await expect(page.getByTestId("doc-name")).toContainText("Mass pushed by a force");
  expect(await editorState<unknown>(page, GRAPH)).toEqual(docBefore);

  // Change and save again: revision 2, and both revisions are listed.
  await page.getByTestId("element-I1").click();
  await setField(page, "param-inertance", "2.5");
  await page.keyboard.press("Control+s");
  await expect(page.getByTestId("message")).toContainText("revision 2");
  await page.getByTestId("revisions").click();
  await expect(page.getByTestId("revision-1")).toBeVisible();
  await expect(page.getByTestId("revision-2")).toBeVisible();
  await page.getByTestId("revision-1").click();
  await expect.poll(() => editorState<unknown>(page, "(s) => s.doc.elements.find(e => e.id === 'I1').parameters")).toEqual({ inertance: 1 });
});

test("unsaved changes survive a reload, and closing the tab warns", async ({ page }) => {
  await openFresh(page);
  await dropElement(page, "C", 200, 200);
  await expect(page.getByTestId("dirty")).toBeVisible();
  await page.reload();
  await expect(page.getByTestId("element-C1")).toBeVisible();
  await expect(page.getByTestId("dirty")).toBeVisible();

  // beforeunload asks the browser to confirm while there are unsaved changes.
  const prevented = await page.evaluate(() => {
    const e = new Event("beforeunload", { cancelable: true });
    window.dispatchEvent(e);
    return e.defaultPrevented;
  });
  expect(prevented).toBe(true);
});

test("download and upload the JSON document", async ({ page }) => {
  await openFresh(page);
  await dropElement(page, "Sf", 150, 150);
  await dropElement(page, "R", 400, 150);
  await drawBond(page, "Sf1", "R1");
  const downloading = page.waitForEvent("download");
  await page.getByTestId("download").click();
  const file = await downloading;
  const path = await file.path();
  const text = (await import("node:fs")).readFileSync(path, "utf8");
  const doc = JSON.parse(text);
  expect(doc.format).toBe("bondstudio-model");
  expect(doc.bonds).toEqual([{ id: "b1", from: "Sf1", to: "R1" }]);

  // New asks before discarding unsaved work.
  page.once("dialog", (d) => void d.dismiss());
  await page.getByTestId("new").click();
  await expect(page.getByTestId("element-Sf1")).toBeVisible();
  page.once("dialog", (d) => void d.accept());
  await page.getByTestId("new").click();
  await expect(page.getByTestId("element-Sf1")).toHaveCount(0);
  await page.getByTestId("upload-input").setInputFiles({ name: "mine.json", mimeType: "application/json", buffer: Buffer.from(text) });
  await expect(page.getByTestId("element-Sf1")).toBeVisible();
  await expect(page.getByTestId("bond-b1")).toBeVisible();

  page.on("dialog", (d) => void d.accept());
  await page.getByTestId("upload-input").setInputFiles({ name: "bad.json", mimeType: "application/json", buffer: Buffer.from('{"format":"x"}') });
  await expect(page.getByTestId("message")).toContainText("bad.json");
  await expect(page.getByTestId("element-Sf1")).toBeVisible();
});
