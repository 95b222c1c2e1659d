import { describe, expect, it } from "vitest";
import { emptyDocument, elementLabel, type ModelDocument } from "./document";
import {
  addBond,
  addElement,
  CommandError,
  copyItems,
  deleteItems,
  freshId,
  moveElements,
  pasteItems,
  pickPort,
  renameElement,
  reverseBonds,
  setElementParameter,
  snap,
  swapPorts,
} from "./commands";
import { library } from "../test/fixtures";

function chain(): ModelDocument {
  let doc = emptyDocument();
  doc = addElement(doc, library, "1", { x: 0, y: 0 }).doc;
  doc = addElement(doc, library, "TF", { x: 200, y: 0 }).doc;
  doc = addElement(doc, library, "0", { x: 400, y: 0 }).doc;
  return doc;
}

describe("addElement", () => {
  it("takes type-based ids, defaults and a snapped position", () => {
    let doc = emptyDocument();
    const a = addElement(doc, library, "C", { x: 33, y: 49 });
    doc = a.doc;
    expect(a.id).toBe("C1");
    expect(doc.elements[0]).toEqual({ id: "C1", type: "C", parameters: { compliance: 1 } });
    expect(doc.layout.elements?.C1).toEqual({ x: 40, y: 40 });
    expect(addElement(doc, library, "C", { x: 0, y: 0 }).id).toBe("C2");
    expect(addElement(doc, library, "0", { x: 0, y: 0 }).id).toBe("j0_1");
  });

  it("refuses a type the library does not have", () => {
    expect(() => addElement(emptyDocument(), library, "Q", { x: 0, y: 0 })).toThrow(CommandError);
  });
});

describe("addBond", () => {
  it("names the ports of two-ports: in at p1, out at p2", () => {
    let doc = chain();
    doc = addBond(doc, library, "j1_1", "TF1").doc;
    doc = addBond(doc, library, "TF1", "j0_1").doc;
    expect(doc.bonds).toEqual([
      { id: "b1", from: "j1_1", to: "TF1", to_port: "p1" },
      { id: "b2", from: "TF1", to: "j0_1", from_port: "p2" },
    ]);
  });

  it("takes the free port when the preferred one is used", () => {
    let doc = chain();
    doc = addBond(doc, library, "TF1", "j0_1").doc; // takes p2
    expect(pickPort(doc, "TF1", "from")).toBe("p1");
    doc = addBond(doc, library, "TF1", "j1_1").doc;
    expect(doc.bonds[1].from_port).toBe("p1");
  });

  it("refuses a third bond on a two-port and a second on a one-port", () => {
    let doc = chain();
    doc = addBond(doc, library, "j1_1", "TF1").doc;
    doc = addBond(doc, library, "TF1", "j0_1").doc;
    expect(() => addBond(doc, library, "j0_1", "TF1")).toThrow(/TF1 \(TF\) takes 2 bonds/);
    doc = addElement(doc, library, "I", { x: 0, y: 200 }).doc;
    doc = addBond(doc, library, "j1_1", "I1").doc;
    expect(() => addBond(doc, library, "j0_1", "I1")).toThrow(/I1 \(I\) takes one bond/);
  });

  it("refuses a bond to itself", () => {
    expect(() => addBond(chain(), library, "j1_1", "j1_1")).toThrow(/itself/);
  });
});

describe("reverseBonds", () => {
  it("swaps ends and ports", () => {
    let doc = chain();
    doc = addBond(doc, library, "j1_1", "TF1").doc;
    doc = reverseBonds(doc, ["b1"]);
    expect(doc.bonds[0]).toEqual({ id: "b1", from: "TF1", to: "j1_1", from_port: "p1" });
  });
});

describe("swapPorts", () => {
  it("swaps p1 and p2 on a two-port's bonds only", () => {
    let doc = chain();
    doc = addBond(doc, library, "j1_1", "TF1").doc;
    doc = addBond(doc, library, "TF1", "j0_1").doc;
    doc = addBond(doc, library, "j1_1", "j0_1").doc;
    const swapped = swapPorts(doc, "TF1");
    expect(swapped.bonds[0]).toMatchObject({ to: "TF1", to_port: "p2" });
    expect(swapped.bonds[1]).toMatchObject({ from: "TF1", from_port: "p1" });
    expect(swapped.bonds[2]).toBe(doc.bonds[2]);
    expect(swapPorts(swapped, "TF1").bonds).toEqual(doc.bonds);
  });
});

describe("deleteItems", () => {
  it("removes an element's bonds and position", () => {
    let doc = chain();
    doc = addBond(doc, library, "j1_1", "TF1").doc;
    doc = addBond(doc, library, "TF1", "j0_1").doc;
    doc = deleteItems(doc, ["TF1"], []);
    expect(doc.elements.map((e) => e.id)).toEqual(["j1_1", "j0_1"]);
    expect(doc.bonds).toEqual([]);
    expect(doc.layout.elements?.TF1).toBeUndefined();
  });
});

describe("moveElements", () => {
  it("returns the same document when nothing moves", () => {
    const doc = chain();
    expect(moveElements(doc, { TF1: { x: 203, y: -4 } })).toBe(doc);
  });
  it("snaps to the grid", () => {
    expect(snap({ x: 29, y: 31 })).toEqual({ x: 20, y: 40 });
    expect(moveElements(chain(), { TF1: { x: 229, y: 31 } }).layout.elements?.TF1).toEqual({ x: 220, y: 40 });
  });
});

describe("setElementParameter", () => {
  it("replaces the other alternatives of a choice", () => {
    let doc = emptyDocument();
    doc = addElement(doc, library, "C", { x: 0, y: 0 }).doc;
    doc = setElementParameter(doc, library, "C1", "stiffness", "Ks1");
    expect(doc.elements[0].parameters).toEqual({ stiffness: "Ks1" });
    doc = setElementParameter(doc, library, "C1", "effort_law", "max(0, Ks1*q)");
    expect(doc.elements[0].parameters).toEqual({ effort_law: "max(0, Ks1*q)" });
  });
});

describe("renameElement", () => {
  it("moves bonds and position to the new id", () => {
    let doc = chain();
    doc = addBond(doc, library, "j1_1", "TF1").doc;
    doc = renameElement(doc, "j1_1", "jA");
    expect(doc.bonds[0].from).toBe("jA");
    expect(doc.layout.elements?.jA).toEqual({ x: 0, y: 0 });
    expect(() => renameElement(doc, "jA", "TF1")).toThrow(/taken/);
    expect(() => renameElement(doc, "jA", "9x")).toThrow(/not a usable id/);
  });
});

describe("copy and paste", () => {
  it("pastes fresh ids, keeps inner bonds, drops bonds to outside", () => {
    let doc = chain();
    doc = addBond(doc, library, "j1_1", "TF1").doc;
    doc = addBond(doc, library, "TF1", "j0_1").doc;
    const clip = copyItems(doc, ["j1_1", "TF1"]);
    expect(clip.bonds.map((b) => b.id)).toEqual(["b1"]);
    const out = pasteItems(doc, clip);
    expect(out.elements).toEqual(["j1_2", "TF2"]);
    expect(out.bonds).toEqual(["b3"]);
    const pasted = out.doc.bonds.find((b) => b.id === "b3");
    expect(pasted).toMatchObject({ from: "j1_2", to: "TF2", to_port: "p1" });
    expect(out.doc.layout.elements?.TF2).toEqual({ x: 240, y: 40 });
  });
});

describe("ids and labels", () => {
  it("freshId skips ids taken by elements, bonds and parameters", () => {
    const doc = { ...emptyDocument(), parameters: { b1: { value: 1 } } };
    expect(freshId(doc, "b")).toBe("b2");
  });
  it("labels in bond-graph notation", () => {
    expect(elementLabel({ id: "JA", type: "I" })).toBe("I: JA");
    expect(elementLabel({ id: "TF1", type: "TF", label: "r1A" })).toBe("TF: r1A");
    expect(elementLabel({ id: "j0_1", type: "0", label: "F1" })).toBe("0");
  });
});

import { parseValue, formatValue } from "./document";
describe("parseValue", () => {
  it("reads numbers as numbers and the rest as expressions", () => {
    expect(parseValue(" 1e-5 ")).toBe(1e-5);
    expect(parseValue("-3")).toBe(-3);
    expect(parseValue(".5")).toBe(0.5);
    expect(parseValue("0.0005*sin(pi*t)")).toBe("0.0005*sin(pi*t)");
    expect(parseValue("Ks1")).toBe("Ks1");
    expect(parseValue("  ")).toBe("");
    expect(formatValue(2.5)).toBe("2.5");
    expect(formatValue(undefined)).toBe("");
  });
});

import { deleteObserver, deleteOutput, setObserver, setOutput } from "./commands";
describe("outputs and observers", () => {
  it("adds, renames in place and deletes outputs", () => {
    let doc = emptyDocument();
    doc = setOutput(doc, "F1", { expression: "b6.e", unit: "N" });
    doc = setOutput(doc, "P", { expression: "b1.P" });
    doc = setOutput(doc, "F_1", { expression: "b6.e", unit: "N" }, "F1");
    expect(Object.keys(doc.outputs)).toEqual(["F_1", "P"]);
    expect(() => setOutput(doc, "P", { expression: "1" })).toThrow(/taken/);
    expect(() => setOutput(doc, "2x", { expression: "1" })).toThrow(/usable/);
    expect(Object.keys(deleteOutput(doc, "P").outputs)).toEqual(["F_1"]);
  });
  it("adds, changes and deletes observers; names are unique across outputs", () => {
    let doc = setOutput(emptyDocument(), "F1", { expression: "x" });
    doc = setObserver(doc, { name: "thetaA", integrand: "wA.f", initial: 1.05 });
    doc = setObserver(doc, { name: "thetaA", integrand: "wA.f", initial: 0 }, 0);
    expect(doc.observers).toEqual([{ name: "thetaA", integrand: "wA.f", initial: 0 }]);
    expect(() => setObserver(doc, { name: "F1", integrand: "1" })).toThrow(/taken/);
    expect(deleteObserver(doc, 0).observers).toEqual([]);
  });
});
