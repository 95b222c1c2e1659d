import { describe, expect, it, vi } from "vitest";
import { EditorStore } from "./store";
import { addBond, addElement, CommandError, deleteItems, moveElements, setModelParameter } from "./commands";
import { library } from "../test/fixtures";
import { readDocument } from "./convert";

function storeWithTwo() {
  const s = new EditorStore();
  s.apply("add", (d) => addElement(d, library, "Se", { x: 0, y: 0 }).doc);
  s.apply("add", (d) => addElement(d, library, "1", { x: 200, y: 0 }).doc);
  return s;
}

describe("EditorStore", () => {
  it("notifies subscribers and records each command", () => {
    const s = new EditorStore();
    const listener = vi.fn();
    s.subscribe(listener);
    s.apply("Add element", (d) => addElement(d, library, "I", { x: 0, y: 0 }).doc);
    expect(listener).toHaveBeenCalled();
    expect(s.getState().canUndo).toBe(true);
    expect(s.getState().undoLabel).toBe("Add element");
  });

  it("a drag gesture is one undo step", () => {
    const s = storeWithTwo();
    const steps = s.history.size;
    s.beginGesture("Move");
    for (let x = 10; x <= 100; x += 10) s.apply("move", (d) => moveElements(d, { Se1: { x, y: 0 } }, 0));
    s.endGesture();
    expect(s.history.size).toBe(steps + 1);
    s.undo();
    expect(s.getState().doc.layout.elements?.Se1).toEqual({ x: 0, y: 0 });
    s.redo();
    expect(s.getState().doc.layout.elements?.Se1).toEqual({ x: 100, y: 0 });
  });

  it("derived state and selection are never in history", () => {
    const s = storeWithTwo();
    const steps = s.history.size;
    s.select({ elements: ["Se1"] });
    s.set({ analysis: { ok: true, causality: {}, diagnostics: [] }, analysisStatus: "ok" });
    expect(s.history.size).toBe(steps);
    s.undo();
    // Undoing the last add drops j1_1; the analysis stays what it was until asked again.
    expect(s.getState().doc.elements.map((e) => e.id)).toEqual(["Se1"]);
    expect(s.getState().analysisStatus).toBe("ok");
  });

  it("prunes the selection of deleted things on undo", () => {
    const s = storeWithTwo();
    s.apply("bond", (d) => addBond(d, library, "Se1", "j1_1").doc);
    s.select({ bonds: ["b1"] });
    s.undo();
    expect(s.getState().selection.bonds).toEqual([]);
  });

  it("returns a command's result and leaves the document unchanged when it throws", () => {
    const s = storeWithTwo();
    const id = s.apply("add", (d) => {
      const r = addElement(d, library, "C", { x: 0, y: 0 });
      return { doc: r.doc, result: r.id };
    });
    expect(id).toBe("C1");
    const before = s.getState().doc;
    expect(() => s.apply("bond", (d) => addBond(d, library, "C1", "C1").doc)).toThrow();
    expect(s.getState().doc).toBe(before);
  });

  it("is dirty after an edit and clean after load or save", () => {
    const s = new EditorStore();
    expect(s.dirty).toBe(false);
    s.apply("add", (d) => addElement(d, library, "R", { x: 0, y: 0 }).doc);
    expect(s.dirty).toBe(true);
    s.markSaved({ id: "m1", revision: 1 });
    expect(s.dirty).toBe(false);
    s.load(readDocument({ format: "bondstudio-model", version: 1, name: "x" }));
    expect(s.dirty).toBe(false);
    expect(s.getState().canUndo).toBe(false);
  });

  it("a read-only shared model takes tuning only: not dirty, tuned parameters listed, reset in one undo step", () => {
    const s = new EditorStore();
    let doc = readDocument({ format: "bondstudio-model", version: 1, name: "shared" });
    doc = addElement(doc, library, "C", { x: 0, y: 0 }).doc;
    doc = setModelParameter(doc, "k", { value: 10, min: 1, max: 100 });
    s.load(doc, { readOnly: true });
    expect(s.getState().readOnly).toBe(true);

    // A structural edit is refused, with a message saying what may be done.
    s.apply("Delete", (d) => deleteItems(d, ["C1"], []));
    expect(s.getState().doc).toBe(doc);
    expect(s.getState().message?.text).toMatch(/read-only.*tuned.*Make a copy/);
    expect(s.getState().canUndo).toBe(false);

    // A slider pull is one gesture, one undo step; tuning is not unsaved work.
    s.beginGesture("Set k");
    for (const v of [20, 30, 40]) s.apply("Set k", (d) => setModelParameter(d, "k", { value: v }));
    s.endGesture();
    expect(s.getState().doc.parameters.k.value).toBe(40);
    expect(s.dirty).toBe(false);
    expect(s.tuned).toEqual(["k"]);
    s.apply("Range", (d) => setModelParameter(d, "k", { max: 1000 }));
    expect(s.getState().doc.parameters.k.max).toBe(100);

    s.resetTuning();
    expect(s.getState().doc).toEqual(doc);
    expect(s.tuned).toEqual([]);
    s.undo();
    expect(s.getState().doc.parameters.k.value).toBe(40);

    // Opened for editing, the same document is dirty once changed and lists nothing as tuned.
    s.load(doc);
    s.apply("Set k", (d) => setModelParameter(d, "k", { value: 50 }));
    expect(s.dirty).toBe(true);
    expect(s.tuned).toEqual([]);
    s.resetTuning();
    expect(s.getState().doc.parameters.k.value).toBe(50);
  });
});

describe("EditorStore.edit", () => {
  it("records an edit, tells the user a command's refusal instead of throwing, rethrows anything else", () => {
    const s = storeWithTwo();
    const steps = s.history.size;
    expect(s.edit("move", (d) => moveElements(d, { Se1: { x: 40, y: 40 } }))).toBe(true);
    expect(s.history.size).toBe(steps + 1);
    const before = s.getState().doc;
    expect(s.edit("rename", () => { throw new CommandError("element id 1 is taken"); })).toBe(false);
    expect(s.getState().doc).toBe(before);
    expect(s.getState().message).toMatchObject({ kind: "error", text: "element id 1 is taken" });
    expect(() => s.edit("broken", () => { throw new TypeError("a bug"); })).toThrow(TypeError);
  });
});
