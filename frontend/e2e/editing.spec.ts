import { expect, test } from "@playwright/test";
import { drawBond, editorState, openFresh } from "./helpers";

test("keyboard: place by key, reverse, copy/paste, delete, undo/redo, help", async ({ page }) => {
  await openFresh(page);
  // Press a palette key, then click where the element goes.
  await page.keyboard.press("s");
  await page.getByTestId("canvas").click({ position: { x: 150, y: 150 } });
  await expect(page.getByTestId("element-Se1")).toBeVisible();
  await page.keyboard.press("1");
  await page.getByTestId("canvas").click({ position: { x: 400, y: 150 } });
  await expect(page.getByTestId("element-j1_1")).toBeVisible();
  await drawBond(page, "Se1", "j1_1");
  await expect(page.getByTestId("bond-b1")).toBeVisible();

  // The new bond is selected: X reverses its power direction.
  await page.keyboard.press("x");
  expect(await editorState(page, "(s) => s.doc.bonds[0]")).toEqual({ id: "b1", from: "j1_1", to: "Se1" });
  await page.keyboard.press("Control+z");
  expect(await editorState(page, "(s) => s.doc.bonds[0]")).toEqual({ id: "b1", from: "Se1", to: "j1_1" });
  await page.keyboard.press("Control+Shift+z");
  expect(await editorState(page, "(s) => s.doc.bonds[0].from")).toBe("j1_1");

  // Select all, copy, paste: a second copy with its bond.
  await page.getByTestId("canvas").click({ position: { x: 700, y: 400 } });
  await page.keyboard.press("Control+a");
  await page.keyboard.press("Control+c");
  await page.keyboard.press("Control+v");
  await expect(page.getByTestId("element-Se2")).toBeVisible();
  await expect(page.getByTestId("bond-b2")).toBeVisible();
  expect(await editorState(page, "(s) => s.selection.elements")).toEqual(["Se2", "j1_2"]);

  // Delete the pasted copy, then undo brings it back.
  await page.keyboard.press("Delete");
  await expect(page.getByTestId("element-Se2")).toHaveCount(0);
  await page.keyboard.press("Control+z");
  await expect(page.getByTestId("element-Se2")).toBeVisible();

  // Moving an element by dragging is one undo step.
  const el = (await page.getByTestId("element-Se1").boundingBox())!;
  const before = await editorState(page, "(s) => s.doc.layout.elements.Se1");
  await page.mouse.move(el.x + 20, el.y + el.height / 2);
  await page.mouse.down();
  for (let i = 1; i <= 10; i++) await page.mouse.move(el.x + 20 + i * 12, el.y + el.height / 2 + i * 8);
  await page.mouse.up();
  const after = await editorState<{ x: number; y: number }>(page, "(s) => s.doc.layout.elements.Se1");
  expect(after).not.toEqual(before);
  expect(after.x % 20).toBe(0); // snapped to the grid
  await page.keyboard.press("Control+z");
  expect(await editorState(page, "(s) => s.doc.layout.elements.Se1")).toEqual(before);
  // Arrow keys nudge the selection one grid step (once, not also by the diagram library).
  await page.getByTestId("element-Se1").click();
  const b0 = await editorState<{ x: number; y: number }>(page, "(s) => s.doc.layout.elements.Se1");
  await page.keyboard.press("ArrowDown");
  expect(await editorState(page, "(s) => s.doc.layout.elements.Se1")).toEqual({ x: b0.x, y: b0.y + 20 });

  // Help lists the shortcuts.
  await page.keyboard.press("?");
  await expect(page.getByTestId("help")).toContainText("Reverse bond direction");
  await expect(page.getByTestId("help")).toContainText("Ctrl+Z");
  await page.keyboard.press("Escape");
  await expect(page.getByTestId("help")).toHaveCount(0);

  // Ctrl+click adds to the selection; Delete then removes both elements and their bonds.
  await page.getByTestId("canvas").click({ position: { x: 700, y: 400 } });
  await page.getByTestId("element-Se2").click();
  await page.getByTestId("element-j1_2").click({ modifiers: ["Control"] });
  expect(await editorState<string[]>(page, "(s) => s.selection.elements.slice().sort()")).toEqual(["Se2", "j1_2"]);
  await page.keyboard.press("Delete");
  await expect(page.getByTestId("element-Se2")).toHaveCount(0);
  await expect(page.getByTestId("element-j1_2")).toHaveCount(0);
  await expect(page.getByTestId("bond-b2")).toHaveCount(0);

  // Shift+P gives the canvas the whole height (for a class), and back.
  await page.keyboard.press("Shift+P");
  await expect(page.getByTestId("bottom-panel")).toBeHidden();
  await page.keyboard.press("Shift+P");
  await expect(page.getByTestId("bottom-panel")).toBeVisible();
});
