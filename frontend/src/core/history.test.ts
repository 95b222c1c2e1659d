import { describe, expect, it } from "vitest";
import { emptyDocument, type ModelDocument } from "./document";
import { addBond, addElement, deleteItems, moveElements, setModelParameter } from "./commands";
import { applyDiff, deepEqual, diffDocuments, History, squashDiffs } from "./history";
import { library } from "../test/fixtures";

function threeElements(): ModelDocument {
  let doc = emptyDocument();
  doc = addElement(doc, library, "Se", { x: 0, y: 0 }).doc;
  doc = addElement(doc, library, "1", { x: 200, y: 0 }).doc;
  doc = addElement(doc, library, "I", { x: 400, y: 0 }).doc;
  doc = addBond(doc, library, "Se1", "j1_1").doc;
  return addBond(doc, library, "j1_1", "I1").doc;
}

describe("diffDocuments", () => {
  it("is empty for the same document", () => {
    const doc = threeElements();
    expect(diffDocuments(doc, doc).size).toBe(0);
  });

  it("records only the records that changed", () => {
    const a = threeElements();
    const b = moveElements(a, { I1: { x: 420, y: 40 } });
    const diff = diffDocuments(a, b);
    expect([...diff.keys()]).toEqual(["position:I1"]);
    expect(diff.get("position:I1")).toMatchObject({ before: { x: 400, y: 0 }, after: { x: 420, y: 40 } });
  });

  it("keeps the index of a removed element so undo restores the order", () => {
    const a = threeElements();
    const b = deleteItems(a, ["j1_1"], []);
    const diff = diffDocuments(a, b);
    expect(diff.get("element:j1_1")?.beforeIndex).toBe(1);
    expect(diff.has("bond:b1")).toBe(true);
    expect(diff.has("bond:b2")).toBe(true);
    const back = applyDiff(b, diff, "undo");
    expect(back.elements.map((e) => e.id)).toEqual(["Se1", "j1_1", "I1"]);
    expect(back.bonds.map((e) => e.id)).toEqual(["b1", "b2"]);
    expect(deepEqual(back, a)).toBe(true);
  });

  it("round-trips redo and undo for parameters and fields", () => {
    const a = threeElements();
    let b = setModelParameter(a, "JA", { value: 1e-5, unit: "kg m^2" });
    b = { ...b, name: "Renamed" };
    const diff = diffDocuments(a, b);
    expect(deepEqual(applyDiff(a, diff, "redo"), b)).toBe(true);
    expect(deepEqual(applyDiff(b, diff, "undo"), a)).toBe(true);
  });
});

describe("squashDiffs", () => {
  it("keeps the first before and the last after", () => {
    const a = threeElements();
    const b = moveElements(a, { I1: { x: 500, y: 0 } });
    const c = moveElements(b, { I1: { x: 600, y: 0 } });
    const d = squashDiffs(diffDocuments(a, b), diffDocuments(b, c));
    expect(d.get("position:I1")).toMatchObject({ before: { x: 400, y: 0 }, after: { x: 600, y: 0 } });
  });

  it("drops a record that came back to where it was", () => {
    const a = threeElements();
    const b = moveElements(a, { I1: { x: 500, y: 0 } });
    const c = moveElements(b, { I1: { x: 400, y: 0 } });
    expect(squashDiffs(diffDocuments(a, b), diffDocuments(b, c)).size).toBe(0);
  });

  it("drops a record added then removed", () => {
    const a = threeElements();
    const b = addElement(a, library, "C", { x: 0, y: 200 }).doc;
    const c = deleteItems(b, ["C1"], []);
    expect(squashDiffs(diffDocuments(a, b), diffDocuments(b, c)).size).toBe(0);
  });
});

describe("History", () => {
  it("undoes and redoes step by step", () => {
    const h = new History();
    const a = threeElements();
    const b = moveElements(a, { I1: { x: 500, y: 0 } });
    const c = setModelParameter(b, "K", { value: 3 });
    h.record("move", diffDocuments(a, b));
    h.record("parameter", diffDocuments(b, c));
    expect(h.size).toBe(2);
    expect(h.undoLabel).toBe("parameter");
    const u1 = h.undo(c);
    expect(deepEqual(u1, b)).toBe(true);
    const u2 = h.undo(u1);
    expect(deepEqual(u2, a)).toBe(true);
    expect(h.canUndo).toBe(false);
    expect(deepEqual(h.redo(u2), b)).toBe(true);
  });

  it("folds a gesture into one step", () => {
    const h = new History();
    let doc = threeElements();
    const start = doc;
    for (let x = 410; x <= 500; x += 10) {
      const next = moveElements(doc, { I1: { x, y: 0 } }, 0);
      h.record("drag", diffDocuments(doc, next), true);
      doc = next;
    }
    h.close();
    expect(h.size).toBe(1);
    expect(deepEqual(h.undo(doc), start)).toBe(true);
  });

  it("a new change clears redo", () => {
    const h = new History();
    const a = threeElements();
    const b = moveElements(a, { I1: { x: 500, y: 0 } });
    h.record("move", diffDocuments(a, b));
    const back = h.undo(b);
    expect(h.canRedo).toBe(true);
    const c = setModelParameter(back, "K", { value: 1 });
    h.record("param", diffDocuments(back, c));
    expect(h.canRedo).toBe(false);
  });

  it("ignores empty diffs", () => {
    const h = new History();
    h.record("nothing", new Map());
    expect(h.canUndo).toBe(false);
  });
});
