/**
 * Finding models (issue #13): the Open dialog's search, your saved models first, a small picture
 * of each graph, rename and delete (to the trash, with Undo) from the dialog; a library model
 * opened there, and a model restored by a reload, are run at once.
 */
import { expect, test, type APIRequestContext, type Page } from "@playwright/test";
import { editorState, keepScreenshot, openFresh } from "./helpers";

test.use({ viewport: { width: 1280, height: 720 } });

/** Save a library model on the server under a name, as another session would have; its id. */
async function saveAs(request: APIRequestContext, library: string, name: string): Promise<string> {
  const doc = await (await request.get(`/api/library/${library}`)).json();
  const r = await request.post("/api/models", { data: { model: doc, name } });
  expect(r.status()).toBe(201);
  return (await r.json()).id;
}

/** The rows of the Open dialog as (kind, name). */
async function rows(page: Page): Promise<[string, string][]> {
  return page.getByTestId("open-entry").evaluateAll((els) => els.map((e) => [e.getAttribute("data-kind") ?? "", e.getAttribute("data-name") ?? ""] as [string, string]));
}

test("search narrows the list, saved models come first with pictures, rename and delete work from the dialog", async ({ page, request }) => {
  const hostile = `Rotor <img src=x onerror="window.__pwned=1"> study`;
  const rotor = await saveAs(request, "active_prosthesis", hostile);
  const tube = await saveAs(request, "string_tube_unlike", "Tube to delete");
  await openFresh(page);
  await page.getByTestId("open").click();
  await expect(page.getByTestId("open-search")).toBeFocused();
  await expect(page.getByTestId(`saved-${rotor}`)).toBeVisible();
  await expect(page.getByTestId("library-active_prosthesis")).toBeVisible();

  // Saved first (latest change first), then the library; every row has a picture with bonds in it.
  const all = await rows(page);
  const kinds = all.map(([k]) => k);
  const library = (await (await request.get("/api/library")).json()) as unknown[];
  const savedCount = Number((await request.get("/api/models")).headers()["x-total-count"]);
  expect(savedCount).toBeGreaterThanOrEqual(2);
  expect(kinds).toEqual([...Array(savedCount).fill("saved"), ...Array(library.length).fill("library")]);
  expect(all.slice(0, 2).map(([, n]) => n)).toEqual(["Tube to delete", hostile]);
  const pictures = page.getByTestId("open-dialog").getByTestId("thumbnail");
  await expect(pictures).toHaveCount(all.length);
  expect(await page.getByTestId(`saved-${rotor}`).locator("line").count()).toBeGreaterThan(5);
  // The hostile name is text.
  await expect(page.getByTestId(`saved-${rotor}`)).toContainText(hostile);
  expect(await page.getByTestId("open-dialog").locator("img").count()).toBe(0);
  await keepScreenshot(page, "open-dialog.png");

  // The search narrows both lists as it is typed, ignoring case.
  await page.getByTestId("open-search").fill("PROSTHESIS");
  const found = await rows(page);
  expect(found.length).toBeLessThan(all.length);
  expect(found).toContainEqual(["library", "active_prosthesis"]);
  expect(found.some(([k]) => k === "saved")).toBe(false); // neither saved name says prosthesis
  await page.getByTestId("open-search").fill("rotor onerror");
  expect((await rows(page))[0]).toEqual(["saved", hostile]);
  expect((await rows(page)).every(([k, n]) => k === "saved" && /rotor/i.test(n))).toBe(true);
  await page.getByTestId("open-search").fill("no model is called this");
  await expect(page.getByTestId("open-entry")).toHaveCount(0);
  await page.getByTestId("open-search").fill("");
  await expect(page.getByTestId("open-entry")).toHaveCount(all.length);

  // Rename: the row shows the new name, which survives a reload.
  await page.getByTestId(`rename-${rotor}`).click();
  await page.getByTestId("rename-input").fill("Rotor, renamed");
  await page.getByTestId("rename-save").click();
  await expect(page.getByTestId(`saved-${rotor}`)).toContainText("Rotor, renamed");
  await page.reload();
  await page.getByTestId("open").click();
  await expect(page.getByTestId(`saved-${rotor}`)).toContainText("Rotor, renamed");

  // Delete: asked first; the row goes, the model is in the trash; Undo brings it back.
  await page.getByTestId(`delete-${tube}`).click();
  await page.getByTestId(`confirm-delete-${tube}`).click();
  await expect(page.getByTestId(`saved-${tube}`)).toHaveCount(0);
  await expect(page.getByTestId("open-trashed")).toContainText("Tube to delete");
  const trash = async () => ((await (await request.get("/api/models?deleted=true")).json()) as { id: string }[]).map((m) => m.id);
  expect(await trash()).toContain(tube);
  await page.getByTestId("open-undo-delete").click();
  await expect(page.getByTestId(`saved-${tube}`)).toBeVisible();
  expect(await trash()).not.toContain(tube);
  await page.getByTestId(`delete-${tube}`).click();
  await page.getByTestId(`confirm-delete-${tube}`).click();
  await expect(page.getByTestId(`saved-${tube}`)).toHaveCount(0);
  expect(await trash()).toContain(tube);

  // Opening a saved model from the dialog opens it under its new name; Escape still closes.
  await page.getByTestId(`saved-${rotor}`).click();
  await expect(page.getByTestId("doc-name")).toContainText("Rotor, renamed");
  await page.getByTestId("open").click();
  await expect(page.getByTestId("open-search")).toBeFocused();
  await page.keyboard.press("Escape");
  await expect(page.getByTestId("open-dialog")).toHaveCount(0);
  expect(await page.evaluate(() => (window as unknown as { __pwned?: number }).__pwned)).toBeUndefined();
});

test("a library model opened from the dialog, and a model restored by a reload, are run without pressing Run", async ({ page }) => {
  test.setTimeout(240_000); // a shared, loaded machine: analysis and simulation bounded generously
  await openFresh(page);
  await page.getByTestId("open").click();
  await page.getByTestId("open-search").fill("string tube unlike");
  await page.getByTestId("library-string_tube_unlike").click();
  await expect(page.getByTestId("diagnostics")).toHaveAttribute("data-status", "ok", { timeout: 90_000 });
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok", { timeout: 90_000 });
  await expect(page.getByTestId("chart-0")).toHaveAttribute("data-checksum", /.+/);
  expect(await editorState<number>(page, "(s) => s.result.t.length")).toBeGreaterThan(10);

  // A reload restores the draft and runs it again.
  await page.reload();
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok", { timeout: 90_000 });
  expect(await editorState<number>(page, "(s) => s.result.t.length")).toBeGreaterThan(10);
});
