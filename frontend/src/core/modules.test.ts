import { describe, expect, it } from "vitest";
import { library } from "../test/fixtures";
import { addBond, addElement, CommandError, reverseBonds } from "./commands";
import { readDocument } from "./convert";
import type { ModelDocument } from "./document";
import { addPoint, bondsAtPort, isModule, modulePorts, pickModulePort, removePoint, renamePoint, setPoint } from "./modules";

/** A RigidBody, a CompliantJoint, a user submodel instance, an Se and a 0-junction. */
function doc(): ModelDocument {
  return readDocument({
    format: "bondstudio-model",
    version: 2,
    name: "modules",
    modules: {
      spring: {
        elements: [{ id: "v", type: "1" }, { id: "K", type: "C" }],
        bonds: [{ id: "b", from: "v", to: "K" }],
        ports: { end: { element: "v" }, pair: { element: "v", dimension: 2 } },
      },
    },
    elements: [
      { id: "body", type: "RigidBody", parameters: { mass: 1, inertia: [1, 1, 1] }, points: { A: [-1, 0, 0], B: [1, 0, 0] } },
      { id: "joint", type: "CompliantJoint" },
      { id: "s", type: "module", module: "spring" },
      { id: "F", type: "Se" },
      { id: "j", type: "0" },
    ],
    bonds: [],
    layout: { elements: {} },
  });
}

const at = (d: ModelDocument, id: string) => d.elements.find((e) => e.id === id)!;

describe("ports of a module", () => {
  it("a RigidBody has one port per point, then omega and com, all of dimension 3", () => {
    const d = doc();
    const ports = modulePorts(d, library, at(d, "body"));
    expect(ports.map((p) => [p.name, p.dimension, p.point])).toEqual([
      ["A", 3, true], ["B", 3, true], ["omega", 3, false], ["com", 3, false],
    ]);
    expect(ports[0].description).toMatch(/point A/);
  });

  it("a CompliantJoint has a, b, wa, wb; a user submodel its own ports", () => {
    const d = doc();
    expect(modulePorts(d, library, at(d, "joint")).map((p) => p.name)).toEqual(["a", "b", "wa", "wb"]);
    expect(modulePorts(d, library, at(d, "s")).map((p) => [p.name, p.dimension])).toEqual([["end", 1], ["pair", 2]]);
    expect(modulePorts(d, library, at(d, "F"))).toEqual([]);
    expect(["body", "joint", "s", "F", "j"].map((id) => isModule(at(d, id), library))).toEqual([true, true, true, false, false]);
  });

  it("a submodel that is not in the document has no ports", () => {
    const d = doc();
    expect(modulePorts(d, library, { id: "x", type: "module", module: "missing" })).toEqual([]);
  });
});

describe("picking a module's port for a new bond", () => {
  it("takes the named port, else the first free one", () => {
    let d = doc();
    expect(pickModulePort(d, library, "body", { port: "com" }).name).toBe("com");
    expect(pickModulePort(d, library, "body").name).toBe("A");
    d = addBond(d, library, "F", "body").doc;
    expect(pickModulePort(d, library, "body").name).toBe("B");
  });

  it("keeps to the dimension the other end asks for", () => {
    const d = doc();
    expect(pickModulePort(d, library, "s", { dimension: 2 }).name).toBe("pair");
    expect(() => pickModulePort(d, library, "s", { dimension: 3 })).toThrow(/no free port of dimension 3/);
    expect(() => pickModulePort(d, library, "s", { port: "pair", dimension: 1 })).toThrow(/dimension 2/);
  });

  it("names the element and its ports when it cannot attach", () => {
    const d = doc();
    expect(() => pickModulePort(d, library, "body", { port: "nope" })).toThrow(CommandError);
    expect(() => pickModulePort(d, library, "body", { port: "nope" })).toThrow(/body has no port nope; its ports are A \[3\], B \[3\], omega \[3\], com \[3\]/);
  });
});

describe("bonds to modules", () => {
  it("a bond to a module takes the port dragged onto and its dimension, and makes the document version 2", () => {
    const d0 = { ...doc(), version: 1 as const };
    const { doc: d, id } = addBond(d0, library, "F", "body", undefined, { toPort: "B" });
    const b = d.bonds.find((x) => x.id === id)!;
    expect(b).toEqual({ id, from: "F", to: "body", to_port: "B", dimension: 3 });
    expect(d.version).toBe(2);
    expect(bondsAtPort(d, "body", "B").map((x) => x.id)).toEqual([id]);
  });

  it("without a port named, the first free one; from a module port the other module's port of the same dimension", () => {
    let d = doc();
    d = addBond(d, library, "F", "body").doc;
    expect(d.bonds[0].to_port).toBe("A");
    // joint.b -> body: body's next free port (B)
    d = addBond(d, library, "joint", "body", undefined, { fromPort: "b" }).doc;
    expect(d.bonds[1]).toMatchObject({ from: "joint", from_port: "b", to: "body", to_port: "B", dimension: 3 });
    // dragged onto body's omega from the joint's knob: the joint's first free port
    d = addBond(d, library, "joint", "body", undefined, { toPort: "omega" }).doc;
    expect(d.bonds[2]).toMatchObject({ from_port: "a", to_port: "omega" });
  });

  it("two module ports of different dimensions cannot be bonded", () => {
    const d = doc();
    expect(() => addBond(d, library, "s", "body", undefined, { fromPort: "end", toPort: "A" })).toThrow(/dimension 3, the other end 1/);
  });

  it("a module takes any number of bonds (a junction port may take several)", () => {
    let d = doc();
    d = addBond(d, library, "F", "body", undefined, { toPort: "omega" }).doc;
    d = addBond(d, library, "j", "body", undefined, { toPort: "omega" }).doc;
    expect(bondsAtPort(d, "body", "omega")).toHaveLength(2);
  });

  it("reversing a bond to a port keeps its ports and its dimension", () => {
    const d = addBond(doc(), library, "F", "body", "b1", { toPort: "A" }).doc;
    expect(reverseBonds(d, ["b1"]).bonds[0]).toEqual({ id: "b1", from: "body", from_port: "A", to: "F", dimension: 3 });
  });
});

describe("a new module element", () => {
  it("a RigidBody starts with the library's default parameters and two points along x", () => {
    const { doc: d, id } = addElement(readDocument({ format: "bondstudio-model", version: 1, name: "n" }), library, "RigidBody", { x: 0, y: 0 });
    const el = d.elements.find((e) => e.id === id)!;
    expect(id).toBe("RigidBody1");
    expect(el.parameters).toMatchObject({ mass: 1, inertia: [0.001, 0.001, 0.001], angle: 0 });
    expect(el.parameters).not.toHaveProperty("gravity");
    expect(el.points).toEqual(library.RigidBody.points!.default);
    expect(el.points).not.toBe(library.RigidBody.points!.default); // a copy, not the library's
    const [a, b] = Object.values(el.points!);
    expect(a[0]).toBeLessThan(0);
    expect(b[0]).toBeGreaterThan(0);
    expect(d.version).toBe(2);
  });
});

describe("points of a RigidBody", () => {
  it("adding a point adds a port; its coordinates can be set", () => {
    let d = doc();
    const r = addPoint(d, library, "body");
    expect(r.name).toBe("P1");
    d = setPoint(r.doc, library, "body", "P1", ["L/2", 0, 1]);
    expect(at(d, "body").points!.P1).toEqual(["L/2", 0, 1]);
    expect(modulePorts(d, library, at(d, "body")).map((p) => p.name)).toEqual(["A", "B", "P1", "omega", "com"]);
    expect(() => setPoint(d, library, "body", "P1", [1, 2])).toThrow(/3 coordinates/);
    expect(setPoint(d, library, "body", "P1", ["L/2", 0, 1])).toBe(d); // no change, same document
  });

  it("renaming a point keeps its place and moves the bonds at its port", () => {
    let d = addBond(doc(), library, "F", "body", "b1", { toPort: "B" }).doc;
    d = renamePoint(d, library, "body", "B", "tip");
    expect(Object.keys(at(d, "body").points!)).toEqual(["A", "tip"]);
    expect(d.bonds[0].to_port).toBe("tip");
    expect(() => renamePoint(d, library, "body", "tip", "omega")).toThrow(/port omega already/);
    expect(() => renamePoint(d, library, "body", "tip", "A")).toThrow(/port A already/);
    expect(() => renamePoint(d, library, "body", "tip", "2x")).toThrow(/not a usable point name/);
  });

  it("a point with a bond cannot be removed; a free one can", () => {
    const d = addBond(doc(), library, "F", "body", "b1", { toPort: "A" }).doc;
    expect(() => removePoint(d, library, "body", "A")).toThrow(/point A of body has bond b1; delete it first/);
    expect(Object.keys(at(removePoint(d, library, "body", "B"), "body").points!)).toEqual(["A"]);
    expect(() => addPoint(d, library, "joint")).toThrow(/only a RigidBody has/);
  });
});
