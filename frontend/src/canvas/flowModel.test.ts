import { describe, expect, it } from "vitest";
import { fromFlow, LAYOUT_SCALE, toEdges, toFlow, toNodes } from "./flowModel";
import { readDocument } from "../core/convert";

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
