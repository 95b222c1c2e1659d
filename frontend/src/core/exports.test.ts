// @vitest-environment jsdom
/** The exports: the bond graph as SVG (valid, every label, user text escaped), the LaTeX document, series named for people. */
import { describe, expect, it } from "vitest";
import prosthesis from "../../../models/active_prosthesis.json";
import { readDocument } from "./convert";
import { elementLabel, type ModelDocument } from "./document";
import { bondGraphSvg, svgSize, xmlEscape } from "./graphSvg";
import { equationsDocument, latexText } from "./latexDocument";
import { axisLabel, describeSeries, legendValue, seriesTitle } from "./signals";
import { hostileDocument, MARKUP } from "../test/hostile";

const doc = readDocument(prosthesis) as ModelDocument;

function parse(svg: string): Document {
  const xml = new DOMParser().parseFromString(svg, "image/svg+xml");
  expect(xml.getElementsByTagName("parsererror")).toHaveLength(0);
  expect(xml.documentElement.nodeName).toBe("svg");
  return xml;
}

const texts = (xml: Document) => [...xml.getElementsByTagName("text")].map((t) => t.textContent);

describe("bondGraphSvg", () => {
  it("is a valid SVG with every element's label, every bond with its line, half-arrow and causal stroke", () => {
    const causality = Object.fromEntries(doc.bonds.map((b, i) => [b.id, i % 2 ? "from" : "to"]));
    const xml = parse(bondGraphSvg(doc, { ok: true, causality, diagnostics: [] }));
    const labels = texts(xml);
    for (const e of doc.elements) expect(labels).toContain(e.type === "0" || e.type === "1" ? e.type : elementLabel(e));
    for (const e of doc.elements.filter((x) => (x.type === "0" || x.type === "1") && x.label)) expect(labels).toContain(e.label);
    for (const b of doc.bonds) expect(labels).toContain(b.id);
    expect(xml.querySelectorAll("g.element")).toHaveLength(doc.elements.length);
    expect(xml.querySelectorAll("g.bond")).toHaveLength(doc.bonds.length);
    expect(xml.querySelectorAll("path.causal-stroke")).toHaveLength(doc.bonds.length);
    expect(xml.getElementsByTagName("title")[0].textContent).toBe(doc.name);
  });
  it("draws no stroke before the analysis, and declares a size that holds the graph", () => {
    const svg = bondGraphSvg(doc, null);
    const xml = parse(svg);
    expect(xml.querySelectorAll("path.causal-stroke")).toHaveLength(0);
    const { width, height } = svgSize(svg);
    expect(width).toBeGreaterThan(300);
    expect(height).toBeGreaterThan(100);
  });
  it("escapes hostile labels and names: they come back as text, never as markup", () => {
    const hostile = hostileDocument();
    const evil = `</text><script>alert(1)</script>&amp; "q" 'a' \u0001\uFFFE]]>`;
    hostile.elements[1] = { ...hostile.elements[1], label: evil }; // a junction's caption
    hostile.name = evil;
    const svg = bondGraphSvg(hostile, null);
    const xml = parse(svg);
    expect(xml.getElementsByTagName("script")).toHaveLength(0);
    expect(xml.getElementsByTagName("img")).toHaveLength(0);
    expect(xml.getElementsByTagName("iframe")).toHaveLength(0);
    const clean = evil.replace("\u0001", "").replace("\uFFFE", "");
    expect(texts(xml)).toContain(clean);
    expect(texts(xml)).toContain(`Se: ${MARKUP}`);
    expect(xml.getElementsByTagName("title")[0].textContent).toBe(clean);
    for (const e of hostile.elements) expect(xml.querySelector(`g.element[data-element="${e.id}"]`)).not.toBeNull();
  });
  it("xmlEscape escapes the five and drops what XML forbids", () => {
    expect(xmlEscape(`<a href="x">&'</a>\u0000\u0008`)).toBe("&lt;a href=&quot;x&quot;&gt;&amp;&apos;&lt;/a&gt;");
    expect(xmlEscape("θ 😀")).toBe("θ 😀");
  });
});

describe("equationsDocument", () => {
  const eqs = [
    { state: "JA.p", latex: "\\dot{p}_{JA} = \\tau_{A} - R p_{JA}" },
    { state: "KPA.q", latex: "\\dot{q}_{KPA} = f" },
  ];
  it("is a LaTeX document with one numbered equation per state and the definitions after", () => {
    const tex = equationsDocument("Active & 100% $x_1$", eqs, [{ name: "f", latex: "f = 1" }]);
    expect(tex.startsWith("\\documentclass{article}\n")).toBe(true);
    expect(tex).toContain("\\usepackage{amsmath}");
    expect(tex).toContain("\\title{Active \\& 100\\% \\$x\\_1\\$: state equations}");
    expect(tex.match(/\\begin\{equation\}/g)).toHaveLength(2);
    expect(tex).toContain("\\dot{p}_{JA} = \\tau_{A} - R p_{JA}\n  \\label{eq:JA.p}");
    expect(tex.indexOf("\\section*{Definitions}")).toBeGreaterThan(tex.indexOf("eq:KPA.q"));
    expect(tex).toContain("\\begin{equation*}\n  f = 1\n\\end{equation*}");
    expect(tex.trimEnd().endsWith("\\end{document}")).toBe(true);
    // Every environment is closed.
    expect(tex.match(/\\begin\{/g)!.length).toBe(tex.match(/\\end\{/g)!.length);
  });
  it("escapes the model's name: no command of the user's gets through", () => {
    expect(latexText("\\input{/etc/passwd}\n~^")).toBe("\\textbackslash{}input\\{/etc/passwd\\} \\textasciitilde{}\\textasciicircum{}");
    expect(equationsDocument("\\write18{rm -rf}", [])).not.toContain("\\write18");
  });
});

describe("series named for people", () => {
  const names = ["JA.p", "KPA.q", "thetaA", "omegaA", "eps", "A_b2.f", "A_b2.e", "A_b6.e", "A_b1.P", "JA.E", "mystery"];
  const info = describeSeries(doc, names);
  it("names a bond's variable by its element and the output that reads the same signal", () => {
    expect(info["A_b2.f"]).toMatchObject({ label: "JA flow (omegaA)", quantity: "angular velocity", unit: "rad/s" });
    expect(info["A_b2.e"]).toMatchObject({ label: "JA effort", quantity: "effort", unit: null });
    expect(info["A_b6.e"].label).toBe("bond A_b6 effort (tauP)"); // between two junctions; tauP reads the 0-junction's effort
    expect(info["A_b1.P"].label).toBe("tauA power");
  });
  it("names states, observers and outputs with their units", () => {
    expect(info["JA.p"]).toMatchObject({ label: "JA momentum", quantity: "momentum" });
    expect(info["KPA.q"]).toMatchObject({ label: "KPA displacement (eps)", unit: "rad", quantity: "angle" });
    expect(info.thetaA).toMatchObject({ label: "thetaA", quantity: "angle", unit: "rad" });
    expect(seriesTitle(info.omegaA)).toBe("omegaA [rad/s]");
    expect(info["JA.E"].label).toBe("JA energy");
    expect(info.mystery).toMatchObject({ label: "mystery", unit: null });
  });
  it("labels a Y axis with the quantity and unit its series share", () => {
    expect(axisLabel([info.thetaA, info.eps])).toBe("angle (rad)");
    expect(axisLabel([info["A_b2.f"], info.omegaA])).toBe("angular velocity (rad/s)");
    expect(axisLabel([info.thetaA, info.omegaA])).toBe("angle, angular velocity");
    expect(axisLabel([])).toBe("");
  });
  it("reads user names that a plain object already has as names", () => {
    const hostile = hostileDocument();
    const h = describeSeries(hostile, ["constructor", "toString", "__proto__.p", "constructor_b.f"]);
    expect(h["constructor"].label).toBe("constructor");
    expect(h["toString"].label).toBe("toString");
    expect(h["__proto__.p"].label).toBe("__proto__ momentum");
    expect(h["constructor_b.f"].label).toBe("__proto__ flow");
  });
  it("writes legend values without -0", () => {
    expect(legendValue(-0)).toBe("0");
    expect(legendValue(-1e-7)).toBe("-1.000e-7");
    expect(legendValue(-0.00012345)).toBe("-1.234e-4");
    expect(legendValue(1234.567)).toBe("1235");
    expect(legendValue(null)).toBe("—");
    expect(legendValue(NaN)).toBe("—");
  });
});

import { studyToCsv } from "./results";
describe("studyToCsv", () => {
  it("writes one row per grid point, the first parameter slowest, a failed run empty", () => {
    const csv = studyToCsv({ axes: [{ parameter: "KP", values: [1, 2] }, { parameter: "KD", values: [10, 20, 30] }], values: [1, 2, 3, 4, null, 6] }, "peak(thetaA)");
    expect(csv.trim().split("\n")).toEqual(["KP,KD,peak(thetaA)", "1,10,1", "1,20,2", "1,30,3", "2,10,4", "2,20,", "2,30,6"]);
  });
  it("quotes a measure name with a comma", () => {
    const csv = studyToCsv({ axes: [{ parameter: "K", values: [1] }], values: [5] }, "difference(a, b)");
    expect(csv.split("\n")[0]).toBe('K,"difference(a, b)"');
  });
});

import { niceTicks, xyPlotSvg } from "./xyPlot";
describe("xyPlotSvg", () => {
  it("draws each curve against x in data order, labels both axes, escapes the labels", () => {
    const svg = xyPlotSvg({
      x: { label: "angle (rad) — <thetaA>", values: [0, 1, 0.5, null, 2] },
      yLabel: "angular velocity (rad/s)",
      curves: [{ label: `w & "v"`, colour: "#1f4e9c", values: [1, 2, 3, 4, 5] }],
      width: 400,
      height: 300,
    });
    const xml = parse(svg);
    expect(xml.querySelector("text.x-label")!.textContent).toBe("angle (rad) — <thetaA>");
    expect(xml.querySelector("text.y-label")!.textContent).toBe("angular velocity (rad/s)");
    expect(xml.querySelector("text.legend")!.textContent).toBe(`w & "v"`);
    // Three points, a break at the missing x, then a new curve piece of one point.
    const d = xml.querySelector("path.curve")!.getAttribute("d")!;
    expect(d.match(/M/g)).toHaveLength(2);
    expect(d.match(/L/g)).toHaveLength(2);
  });
  it("picks round ticks", () => {
    expect(niceTicks(0, 1)).toEqual([0, 0.2, 0.4, 0.6, 0.8, 1]);
    expect(niceTicks(-0.03, 0.031)).toEqual([-0.02, 0, 0.02]); // a step of 0.02 for about five
    expect(niceTicks(5, 5)).toEqual([5]);
  });
});
