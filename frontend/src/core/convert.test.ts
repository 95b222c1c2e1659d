import { describe, expect, it } from "vitest";
import { analysisKey, DocumentError, layOutMissing, parseDocument, readDocument, serializeDocument } from "./convert";
import { emptyDocument } from "./document";
import { moveElements } from "./commands";

const minimal = {
  format: "bondstudio-model",
  version: 1,
  name: "RC",
  elements: [
    { id: "U", type: "Se", parameters: { effort: 1 } },
    { id: "j", type: "0" },
    { id: "C1", type: "C" },
    { id: "R1", type: "R" },
  ],
  bonds: [
    { id: "b1", from: "U", to: "j" },
    { id: "b2", from: "j", to: "C1" },
    { id: "b3", from: "j", to: "R1" },
  ],
};

describe("readDocument", () => {
  it("fills in defaults", () => {
    const doc = readDocument(minimal);
    expect(doc.parameters).toEqual({});
    expect(doc.simulation.method).toBe("LSODA");
    expect(doc.plots).toEqual([]);
  });

  it("lays out elements without positions, by distance from the source", () => {
    const doc = readDocument(minimal);
    const p = doc.layout.elements!;
    expect(Object.keys(p).sort()).toEqual(["C1", "R1", "U", "j"]);
    expect(p.U.x).toBeLessThan(p.j.x);
    expect(p.j.x).toBeLessThan(p.C1.x);
    expect(p.C1.x).toBe(p.R1.x);
    expect(p.C1.y).not.toBe(p.R1.y);
  });

  it("keeps positions that are given", () => {
    const doc = readDocument({ ...minimal, layout: { elements: { U: { x: 500, y: 500 } }, zoom: 2 } });
    expect(doc.layout.elements!.U).toEqual({ x: 500, y: 500 });
    expect(doc.layout.zoom).toBe(2);
  });

  it("refuses what is not a model document, saying why", () => {
    expect(() => readDocument([])).toThrow(DocumentError);
    expect(() => readDocument({ format: "other", version: 1 })).toThrow(/"format" must be "bondstudio-model"/);
    expect(() => readDocument({ format: "bondstudio-model", version: 9 })).toThrow(/newer than this editor/);
    expect(() => readDocument({ format: "bondstudio-model", version: 1, elements: {} })).toThrow(/"elements" must be a list/);
    expect(() => readDocument({ ...minimal, bonds: [{ id: "b1", from: "U" }] })).toThrow(/bonds\[0\]/);
    expect(() => parseDocument("{nope")).toThrow(/not valid JSON/);
  });

  it("round-trips through serializeDocument", () => {
    const doc = readDocument(minimal);
    expect(parseDocument(serializeDocument(doc))).toEqual(doc);
  });
});

describe("analysisKey", () => {
  it("ignores the layout but not the model", () => {
    const doc = readDocument(minimal);
    const moved = moveElements(doc, { U: { x: 1000, y: 1000 } });
    expect(analysisKey(moved)).toBe(analysisKey(doc));
    const tuned = { ...doc, parameters: { K: { value: 2, min: 0, max: 5 } } };
    const retuned = { ...doc, parameters: { K: { value: 3, min: 0, max: 5 } } };
    expect(analysisKey(tuned)).toBe(analysisKey(retuned));
    const expr = { ...doc, parameters: { K: { value: "2*" } } };
    expect(analysisKey(expr)).not.toBe(analysisKey(tuned));
    const changed = { ...doc, bonds: doc.bonds.slice(1) };
    expect(analysisKey(changed)).not.toBe(analysisKey(doc));
  });
});

describe("layOutMissing", () => {
  it("returns the document itself when every element has a position", () => {
    const doc = emptyDocument();
    expect(layOutMissing(doc)).toBe(doc);
  });
});

describe("migrations and unknown fields", () => {
  it("keeps the version a document came with, and refuses versions it does not know", () => {
    expect(readDocument(minimal).version).toBe(1);
    expect(readDocument({ ...minimal, version: 2 }).version).toBe(2);
    expect(() => readDocument({ ...minimal, version: 3 })).toThrow(/version 3 is newer/);
    expect(() => readDocument({ ...minimal, version: 0 })).toThrow(/whole number from 1/);
  });
  it("keeps fields the editor does not edit (modules, scene)", () => {
    const scene = { links: [{ name: "index" }] };
    const doc = readDocument({ ...minimal, version: 2, modules: { m: { elements: [] } }, scene });
    expect(doc.scene).toEqual(scene);
    expect(doc.modules).toEqual({ m: { elements: [] } });
    expect(parseDocument(serializeDocument(doc)).scene).toEqual(scene);
  });
});
