import { describe, expect, it } from "vitest";
import { ACTIONS, actionForKey, describeKey, matches, runAction, type ActionContext } from "./actions";
import { EditorStore } from "./store";
import { addBond, addElement } from "./commands";
import { library } from "../test/fixtures";

function ctx(): ActionContext {
  const store = new EditorStore();
  store.apply("a", (d) => addElement(d, library, "Se", { x: 0, y: 0 }).doc);
  store.apply("a", (d) => addElement(d, library, "1", { x: 200, y: 0 }).doc);
  store.apply("b", (d) => addBond(d, library, "Se1", "j1_1").doc);
  return { store, clipboard: { current: null } };
}

describe("key matching", () => {
  it("tells Ctrl+Z from Ctrl+Shift+Z", () => {
    expect(actionForKey({ key: "z", ctrlKey: true })?.id).toBe("undo");
    expect(actionForKey({ key: "Z", ctrlKey: true, shiftKey: true })?.id).toBe("redo");
    expect(actionForKey({ key: "y", metaKey: true })?.id).toBe("redo");
    expect(actionForKey({ key: "x" })?.id).toBe("reverse");
    expect(actionForKey({ key: "x", ctrlKey: true })?.id).toBe("cut");
    expect(actionForKey({ key: "q" })).toBeUndefined();
    expect(matches({ key: "z", ctrlKey: true, altKey: true }, { key: "z", mod: true })).toBe(false);
  });

  it("every action has a distinct binding", () => {
    const seen = new Set<string>();
    for (const a of ACTIONS) for (const k of a.keys) {
      const d = describeKey(k);
      expect(seen.has(d), d).toBe(false);
      seen.add(d);
    }
    expect(describeKey({ key: "z", mod: true, shift: true })).toBe("Ctrl+Shift+Z");
  });
});

describe("actions", () => {
  it("delete is disabled without a selection, then deletes the selected element and its bonds", () => {
    const c = ctx();
    const del = ACTIONS.find((a) => a.id === "delete")!;
    expect(runAction(del, c)).toBe(false);
    c.store.select({ elements: ["j1_1"] });
    expect(runAction(del, c)).toBe(true);
    expect(c.store.getState().doc.elements.map((e) => e.id)).toEqual(["Se1"]);
    expect(c.store.getState().doc.bonds).toEqual([]);
    runAction(ACTIONS.find((a) => a.id === "undo")!, c);
    expect(c.store.getState().doc.bonds.length).toBe(1);
  });

  it("arrow keys move the selected elements one grid step", () => {
    const c = ctx();
    expect(runAction(actionForKey({ key: "ArrowRight" })!, c)).toBe(false); // nothing selected
    c.store.select({ elements: ["Se1", "j1_1"] });
    runAction(actionForKey({ key: "ArrowRight" })!, c);
    runAction(actionForKey({ key: "ArrowUp" })!, c);
    expect(c.store.getState().doc.layout.elements).toEqual({ Se1: { x: 20, y: -20 }, j1_1: { x: 220, y: -20 } });
  });

  it("reverse flips the selected bond in one undo step", () => {
    const c = ctx();
    c.store.select({ bonds: ["b1"] });
    runAction(actionForKey({ key: "x" })!, c);
    expect(c.store.getState().doc.bonds[0]).toMatchObject({ from: "j1_1", to: "Se1" });
    c.store.undo();
    expect(c.store.getState().doc.bonds[0]).toMatchObject({ from: "Se1", to: "j1_1" });
  });

  it("copy then paste twice gives two new, offset copies, each selected", () => {
    const c = ctx();
    c.store.select({ elements: ["Se1", "j1_1"] });
    runAction(actionForKey({ key: "c", ctrlKey: true })!, c);
    runAction(actionForKey({ key: "v", ctrlKey: true })!, c);
    expect(c.store.getState().selection.elements).toEqual(["Se2", "j1_2"]);
    runAction(actionForKey({ key: "v", ctrlKey: true })!, c);
    const pos = c.store.getState().doc.layout.elements!;
    expect(pos.Se3.x).toBeGreaterThan(pos.Se2.x);
    expect(c.store.getState().doc.bonds.length).toBe(3);
  });

  it("O opens the selected module, Esc goes back out and selects it; edits are refused inside", () => {
    const c = ctx();
    c.store.set({ library });
    c.store.apply("body", (d) => addElement(d, library, "RigidBody", { x: 400, y: 0 }).doc);
    c.store.select({ elements: ["Se1"] });
    const open = actionForKey({ key: "o" })!;
    expect(open.id).toBe("open-module");
    expect(runAction(open, c)).toBe(false); // an Se is not a module
    c.store.select({ elements: ["RigidBody1"] });
    expect(runAction(open, c)).toBe(true);
    expect(c.store.getState().openModule).toEqual({ path: ["RigidBody1"] });
    expect(c.store.getState().selection.elements).toEqual([]);
    // inside, nothing changes the document
    const before = c.store.getState().doc;
    c.store.apply("Add", (d) => addElement(d, library, "C", { x: 0, y: 200 }).doc);
    c.store.undo();
    expect(c.store.getState().doc).toBe(before);
    expect(c.store.getState().message?.text).toMatch(/Inside RigidBody1 nothing is edited/);
    runAction(actionForKey({ key: "Escape" })!, c);
    expect(c.store.getState().openModule).toBeNull();
    expect(c.store.getState().selection.elements).toEqual(["RigidBody1"]);
    c.store.undo(); // editing again once out
    expect(c.store.getState().doc.elements.map((e) => e.id)).toEqual(["Se1", "j1_1"]);
  });

  it("Esc goes out one level of nested modules at a time", () => {
    const c = ctx();
    c.store.openModuleView(["P", "inner"]);
    runAction(actionForKey({ key: "Escape" })!, c);
    expect(c.store.getState().openModule).toEqual({ path: ["P"] });
    c.store.closeModuleView(Infinity);
    expect(c.store.getState().openModule).toBeNull();
  });
});
