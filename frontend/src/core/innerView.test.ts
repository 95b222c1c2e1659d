import { describe, expect, it } from "vitest";
import inner from "../test/link1-inner.json";
import { breadcrumb, innerAnalysis, innerView, portMarkerId, resolveEnd, type InnerGraph } from "./innerView";
import { readDocument } from "./convert";
import type { Bond } from "./document";

/** The answer of POST /api/modules/inner for link1 of models/two_link_finger.json (a snapshot). */
const link1 = inner as unknown as InnerGraph;
/** The finger's bonds at link1: c1 (to O1), c2 (to omega), c3 (from O2), c4 (from omega). */
const outer: Bond[] = [
  { id: "c1", from: "j1", from_port: "b", to: "link1", to_port: "O1", dimension: 3 },
  { id: "c2", from: "j1", from_port: "wb", to: "link1", to_port: "omega", dimension: 3 },
  { id: "c3", from: "link1", from_port: "O2", to: "j2", to_port: "a", dimension: 3 },
  { id: "c4", from: "link1", from_port: "omega", to: "j2", to_port: "wa", dimension: 3 },
];

describe("inner view of a module", () => {
  const view = innerView(link1, outer);
  const pos = (id: string) => view.doc.layout.elements![id];
  const port = (name: string) => view.ports.find((p) => p.name === name)!;

  it("is a document of the inner elements and bonds, every element placed", () => {
    expect(view.doc.elements.map((e) => e.id)).toEqual(link1.elements.map((e) => e.id));
    expect(view.doc.bonds).toHaveLength(link1.bonds.length);
    expect(view.dropped).toEqual([]);
    for (const e of link1.elements) expect(pos(e.id), e.id).toBeDefined();
    // vector bonds keep their dimension
    expect(view.doc.bonds.find((b) => b.id === "bM")!.dimension).toBe(3);
  });

  it("attaches a bond to one component of a vector junction to the junction, with a note", () => {
    const bJx = view.doc.bonds.find((b) => b.id === "bJx")!;
    expect([bJx.from, bJx.to]).toEqual(["w", "Jx"]);
    expect(view.notes.bJx).toBe("(w_x)");
    expect(view.notes.bM).toBeUndefined();
    const elements = new Map(link1.elements.map((e) => [e.id, e]));
    expect(resolveEnd("w_z", elements)).toEqual({ element: "w", component: "z" });
    expect(resolveEnd("M_x", elements)).toBeNull(); // not a junction: no component to name
    expect(resolveEnd("nowhere", elements)).toBeNull();
  });

  it("lays the power flow out left to right", () => {
    // v_C -> F_O1 -> v_O1 and w -> rot_O1 -> F_O1
    expect(pos("vC").x).toBeLessThan(pos("S_O1").x);
    expect(pos("w").x).toBeLessThan(pos("rot_O1").x);
    expect(pos("rot_O1").x).toBeLessThan(pos("S_O1").x);
    expect(pos("S_O1").x).toBeLessThan(pos("P_O1").x);
  });

  it("puts each port beside its inner element, on the nearer edge of the graph", () => {
    expect(port("O2")).toMatchObject({ element: "P_O2", dimension: 3, side: "right", inward: false, bonds: ["c3"] });
    expect(port("O1")).toMatchObject({ element: "P_O1", side: "right", inward: true });
    expect(port("omega")).toMatchObject({ element: "w", side: "left" });
    expect(port("com")).toMatchObject({ element: "vC", side: "left", bonds: [] });
    expect(port("O2").position.x).toBeGreaterThan(pos("P_O2").x);
    expect(port("omega").position.x).toBeLessThan(pos("w").x);
    expect(port("O2").id).toBe(portMarkerId("O2"));
  });

  it("routes the long bonds of v_C around what lies between", () => {
    // bv_O1 runs from v_C to F_O1 past the column of the MTFs and I: M
    expect(view.bends.bv_O1?.length).toBeGreaterThan(0);
    expect(view.bends.bM).toBeUndefined();
  });

  it("leaves out a bond that names nothing inside", () => {
    const broken = { ...link1, bonds: [...link1.bonds, { id: "bad", from: "ghost", to: "M" }] } as InnerGraph;
    expect(innerView(broken).dropped).toEqual(["bad"]);
  });

  it("carries the whole model's strokes and storage causality", () => {
    const a = innerAnalysis(link1);
    expect(a.ok).toBe(true);
    expect(a.causality.bM).toBe("to");
    expect(a.storage?.M).toBe("integral");
  });

  it("names where it is: the model, then the instance and its type", () => {
    expect(breadcrumb("Two-link finger", link1, ["link1"])).toEqual(["Two-link finger", "link1 (RigidBody)"]);
    expect(breadcrumb("Two-link finger", null, ["link1"])).toEqual(["Two-link finger", "link1"]);
    expect(breadcrumb("M", { path: ["P", "q"], type: "module", module: "cell" }, ["P", "q"])).toEqual(["M", "P", "q (module cell)"]);
  });

  it("reads as a document the editor can open", () => {
    expect(readDocument(JSON.parse(JSON.stringify(view.doc))).elements).toHaveLength(link1.elements.length);
  });
});
