/**
 * User names that a plain object already answers (`__proto__`, `constructor`, `toString`...) are
 * ordinary keys everywhere the editor keeps things by name: series, positions, parameters, the
 * library, module points.
 */
import { describe, expect, it } from "vitest";
import { hostileDocument, hostileResult } from "../test/hostile";
import { library } from "../test/fixtures";
import { numericParameters } from "../api/live";
import { copyItems, deleteModelParameter, moveElements, pasteItems, renameElement, setModelParameter, setOutput } from "./commands";
import { positionOf } from "./document";
import { dict, dictOf, hasOwn, own, PROTOTYPE_NAMES } from "./keys";
import { fileNameFor, resultToCsv, seriesOf } from "./results";
import { isTuning, resetTuning, tunedParameters } from "./tuning";
import { isModule } from "./modules";

describe("own, hasOwn, dict", () => {
  it("answers only own keys, and a dict keeps any name as a key", () => {
    const plain: Record<string, number> = { a: 1 };
    const d = dict<number>();
    for (const name of PROTOTYPE_NAMES) {
      expect(own(plain, name)).toBeUndefined();
      expect(hasOwn(plain, name)).toBe(false);
      d[name] = 7;
    }
    expect(Object.keys(d).sort()).toEqual([...PROTOTYPE_NAMES].sort());
    expect(own(d, "__proto__")).toBe(7);
    expect(JSON.parse(JSON.stringify(dictOf(d)))).toEqual(JSON.parse(JSON.stringify(d)));
  });
});

describe("results with hostile series names", () => {
  it("finds each series by name and nothing for a name it lacks", () => {
    const r = hostileResult();
    expect(seriesOf(r, "__proto__.p")).toEqual([0, 0, 0]);
    expect(seriesOf(r, "constructor")).toEqual([0, 3, 6]);
    expect(seriesOf(r, "toString")).toEqual([0, 2, 4]);
    for (const absent of ["valueOf", "hasOwnProperty", "__proto__", "isPrototypeOf"]) expect(seriesOf(r, absent)).toBeUndefined();
  });

  it("writes every series to CSV", () => {
    const csv = resultToCsv(hostileResult()).trim().split("\n");
    expect(csv[0]).toBe("t,__proto__.p,constructor.q,toString,constructor,propertyIsEnumerable,__proto__b.e,__proto__b.f,__proto__.E");
    expect(csv[2].split(",")).toHaveLength(9);
    expect(csv[2]).toBe("0.5,0,1,2,3,4,5,6,7");
  });

  it("names downloads with safe characters only", () => {
    expect(fileNameFor(`N <img src=x onerror="a()">/../..\\x`, "png")).toBe("N_img_src_x_onerror_a_.._.._x.png");
    expect(fileNameFor("../.hidden", "csv")).toBe("hidden.csv");
    expect(fileNameFor("<>", "csv")).toBe("model.csv");
    expect(fileNameFor("a".repeat(500), "csv")).toHaveLength(84);
  });
});

describe("documents with hostile ids and names", () => {
  it("gives every element a position of its own when read", () => {
    const doc = hostileDocument();
    expect(Object.keys(doc.parameters)).toContain("__proto__");
    for (const e of doc.elements) {
      const p = positionOf(doc, e.id);
      expect(p, e.id).toBeDefined();
      expect(Number.isFinite(p!.x) && Number.isFinite(p!.y), e.id).toBe(true);
    }
    expect(Object.keys(doc.layout.elements!).sort()).toEqual(doc.elements.map((e) => e.id).sort());
    expect(positionOf(doc, "isPrototypeOf")).toBeUndefined();
  });

  it("moves, renames, copies and pastes elements named like Object.prototype", () => {
    let doc = hostileDocument();
    doc = moveElements(doc, dict([["__proto__", { x: 400, y: 400 }], ["constructor", { x: 420, y: 400 }]]));
    expect(positionOf(doc, "__proto__")).toEqual({ x: 400, y: 400 });
    expect(positionOf(doc, "constructor")).toEqual({ x: 420, y: 400 });
    const renamed = renameElement(doc, "valueOf", "__defineGetter__");
    expect(positionOf(renamed, "__defineGetter__")).toEqual(positionOf(doc, "valueOf"));
    const back = renameElement(renameElement(deleteModelParameter(doc, "__proto__"), "__proto__", "P1"), "P1", "__proto__");
    expect(positionOf(back, "__proto__")).toEqual({ x: 400, y: 400 });
    const pasted = pasteItems(doc, copyItems(doc, ["__proto__", "constructor"]));
    expect(pasted.elements).toHaveLength(2);
    for (const id of pasted.elements) expect(positionOf(pasted.doc, id)).toEqual(expect.objectContaining({ x: expect.any(Number) }));
  });

  it("adds, finds and removes parameters and outputs named like Object.prototype", () => {
    let doc = hostileDocument();
    doc = setModelParameter(doc, "toLocaleString", { value: 3 });
    expect(doc.parameters.toLocaleString).toEqual({ value: 3 });
    expect(renameElement(doc, "toString", "propertyIsEnumerable2").elements.some((e) => e.id === "propertyIsEnumerable2")).toBe(true);
    expect(() => renameElement(doc, "toString", "hasOwnProperty")).toThrow(/taken/);
    expect(() => setOutput(doc, "valueOf2", { expression: "1" })).not.toThrow();
    expect(deleteModelParameter(doc, "__proto__").parameters).not.toHaveProperty(["__proto__"]);
    expect(deleteModelParameter(doc, "toString")).toBe(doc);
  });

  it("sends every numeric parameter to the live channel, __proto__ included", () => {
    const values = numericParameters(hostileDocument());
    expect(Object.keys(values).sort()).toEqual(["__proto__", "hasOwnProperty", "isPrototypeOf", "valueOf"]);
    expect(JSON.parse(JSON.stringify(values)).__proto__).toBe(1);
  });

  it("tunes and resets a parameter named __proto__", () => {
    const shared = hostileDocument();
    const tuned = setModelParameter(shared, "__proto__", { value: 5 });
    expect(isTuning(shared, tuned)).toBe(true);
    expect(tunedParameters(tuned, shared)).toEqual(["__proto__"]);
    expect(resetTuning(tuned, shared).parameters["__proto__"].value).toBe(1);
    expect(isTuning(shared, setModelParameter(shared, "constructor", { value: 5 }))).toBe(false);
  });

  it("knows no element type named constructor", () => {
    expect(own(library, "constructor")).toBeUndefined();
    expect(isModule({ type: "constructor" }, library)).toBe(false);
  });
});
