import { describe, expect, it } from "vitest";
import { fromFlow, LAYOUT_SCALE, toEdges, toFlow, toNodes } from "./flowModel";
import { readDocument } from "../core/convert";
import { library } from "../test/fixtures";

const doc = readDocument({
  format: "bondstudio-model",
  version: 1,
  name: "t",
  elements: [
    { id: "S", type: "Se" },
    { id: "j", type: "0", label: "F1" },
    { id: "C1", type: "C", label: "Ks" },
  ],
  bonds: [
    { id: "b1", from: "S", to: "j" },
    { id: "b2", from: "j", to: "C1" },
    { id: "b9", from: "j", to: "gone" },
  ],
  layout: { elements: { S: { x: 0, y: 0 }, j: { x: 100, y: 0 }, C1: { x: 200, y: 40 } } },
});

describe("flow model", () => {
  it("places nodes at the scaled layout, labelled in bond-graph notation", () => {
    const nodes = toNodes(doc, { elements: ["j"], bonds: [] }, null, {});
    expect(nodes.map((n) => n.data.label)).toEqual(["Se: S", "0", "C: Ks"]);
    expect(nodes[2].position).toEqual({ x: 200 * LAYOUT_SCALE, y: 40 * LAYOUT_SCALE });
    expect(nodes.map((n) => n.selected)).toEqual([false, true, false]);
    // A junction shows its label as a caption under its 0 or 1.
    expect(nodes.map((n) => n.data.caption)).toEqual([null, "F1", null]);
    expect(fromFlow(toFlow({ x: 20, y: 40 }))).toEqual({ x: 20, y: 40 });
  });

  it("marks elements named by diagnostics; an unbonded element only as a warning", () => {
    const analysis = {
      ok: false,
      causality: { b1: "to" },
      diagnostics: [
        { code: "dangling-port", message: "", severity: "error", elements: ["C1"] },
        { code: "causal-conflict", message: "", severity: "error", elements: ["S"], bonds: ["b2"] },
      ],
    };
    const nodes = toNodes(doc, { elements: [], bonds: [] }, analysis, {});
    expect(nodes.map((n) => n.data.problem)).toEqual(["error", null, "warning"]);
    const edges = toEdges(doc, { elements: [], bonds: ["b1"] }, analysis);
    // A bond to a missing element is not drawn.
    expect(edges.map((e) => e.id)).toEqual(["b1", "b2"]);
    expect(edges[0]).toMatchObject({ source: "S", target: "j", selected: true, data: { stroke: "to", kind: "integral" } });
    expect(edges[1].data).toMatchObject({ stroke: null, kind: "conflict", dimension: 1 });
  });
});

describe("flow model of modules", () => {
  const finger = readDocument({
    format: "bondstudio-model",
    version: 2,
    name: "f",
    elements: [
      { id: "G", type: "Sf" },
      { id: "link1", type: "RigidBody", parameters: { mass: 1, inertia: [1, 1, 1] }, points: { O1: [-1, 0, 0], O2: [1, 0, 0] } },
      { id: "T", type: "Se" },
    ],
    bonds: [
      { id: "g", from: "G", to: "link1", to_port: "O1", dimension: 3 },
      { id: "t", from: "T", to: "link1", to_port: "O2", dimension: 3 },
    ],
    layout: { elements: { G: { x: -300, y: 0 }, link1: { x: 0, y: 0 }, T: { x: 300, y: 0 } } },
  });

  it("draws a module as a block node with its ports, each bonded one facing its neighbour", () => {
    const nodes = toNodes(finger, { elements: [], bonds: [] }, null, {}, library);
    const block = nodes[1];
    expect(block.type).toBe("module");
    expect(block.data.label).toBe("link1");
    expect(block.data.module!.typeLabel).toBe("RigidBody");
    const ports = Object.fromEntries(block.data.module!.ports.map((p) => [p.name, p]));
    expect(Object.keys(ports)).toEqual(["O1", "O2", "omega", "com"]);
    expect([ports.O1.side, ports.O2.side]).toEqual(["left", "right"]);
    expect([ports.O1.bonds, ports.omega.bonds, ports.O1.dimension]).toEqual([1, 0, 3]);
    // without the library, as before: a plain element
    expect(toNodes(finger, { elements: [], bonds: [] }, null, {})[1].type).toBe("element");
    expect(nodes[0].type).toBe("element");
  });

  it("moves a port to the other side when its neighbour moves there", () => {
    const moved = { ...finger, layout: { elements: { ...finger.layout.elements, G: { x: 400, y: 10 } } } };
    const ports = toNodes(moved, { elements: [], bonds: [] }, null, {}, library)[1].data.module!.ports;
    expect(ports.find((p) => p.name === "O1")!.side).toBe("right");
  });

  it("gives a bond to a port its port names and dimension", () => {
    expect(toEdges(finger, { elements: [], bonds: [] }, null)[0].data).toMatchObject({ toPort: "O1", fromPort: null, dimension: 3 });
  });
});
