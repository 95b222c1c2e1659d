import { expect, test } from "@playwright/test";
import { drawBond, dropElement, editorState, openFresh, selectElement, setField, waitForAnalysis, keepScreenshot } from "./helpers";

// The unlike string-tube graph of the paper's Fig. 3, drawn with the mouse. Ids are those the
// editor gives (type + number), in the order the elements are dropped; the comment is the paper's name.
const ELEMENTS: [string, string, number, number][] = [
  ["Se", "Se1", 50, 320], // tauA
  ["1", "j1_1", 230, 320], // wA: active joint
  ["I", "I1", 120, 440], // JA
  ["R", "R1", 220, 560], // RjointA
  ["TF", "TF1", 350, 220], // r1A
  ["0", "j0_1", 530, 220], // F1: string 1 tension
  ["1", "j1_2", 530, 130], // string 1 stretch rate
  ["C", "C1", 440, 40], // Ks1
  ["R", "R2", 620, 40], // Rs1
  ["TF", "TF2", 710, 220], // -r1P
  ["TF", "TF3", 350, 420], // -r2A
  ["0", "j0_2", 530, 420], // F2: string 2 tension
  ["1", "j1_3", 530, 510], // string 2 stretch rate
  ["C", "C2", 440, 600], // Ks2
  ["R", "R3", 620, 600], // Rs2
  ["TF", "TF4", 710, 420], // r2P
  ["1", "j1_4", 870, 320], // wP: passive joint
  ["I", "I2", 910, 440], // JP
  ["R", "R4", 1050, 320], // RjointP
];

const BONDS: [string, string][] = [
  ["Se1", "j1_1"],
  ["j1_1", "I1"],
  ["j1_1", "R1"],
  ["j1_1", "TF1"],
  ["TF1", "j0_1"],
  ["j0_1", "j1_2"], // b6: its effort is the tension F1
  ["j1_2", "C1"],
  ["j1_2", "R2"],
  ["j0_1", "TF2"],
  ["TF2", "j1_4"],
  ["j1_1", "TF3"],
  ["TF3", "j0_2"],
  ["j0_2", "j1_3"], // b13: tension F2
  ["j1_3", "C2"],
  ["j1_3", "R3"],
  ["j0_2", "TF4"],
  ["TF4", "j1_4"],
  ["j1_4", "I2"],
  ["j1_4", "R4"],
];

test("build the unlike string-tube graph with the mouse, see the strokes, run it and plot the tensions", async ({ page }) => {
  await page.setViewportSize({ width: 1800, height: 1300 });
  await openFresh(page);

  for (const [type, id, x, y] of ELEMENTS) {
    await dropElement(page, type, x, y);
    await expect(page.getByTestId(`element-${id}`)).toBeVisible();
  }
  for (const [i, [from, to]] of BONDS.entries()) {
    await drawBond(page, from, to);
    await expect(page.getByTestId(`bond-b${i + 1}`)).toBeVisible();
  }
  expect(await editorState<number>(page, "(s) => s.doc.bonds.length")).toBe(19);

  // Parameters of the paper's Section IV.C, typed into the side panel.
  await selectElement(page, "Se1");
  await setField(page, "param-effort", "0.0005*sin(pi*t)");
  for (const [id, value] of [["I1", "1e-5"], ["I2", "1.2e-5"]]) {
    await selectElement(page, id);
    await setField(page, "param-inertance", value);
  }
  for (const id of ["R1", "R4"]) {
    await selectElement(page, id);
    await setField(page, "param-resistance", "1e-4");
  }
  for (const id of ["C1", "C2"]) {
    await selectElement(page, id);
    await page.getByTestId("choice-law").selectOption("stiffness");
    await setField(page, "param-stiffness", "1e5");
  }
  // Strings pull only (eq. 13): the damper's law clips the tension at zero.
  for (const [id, c] of [["R2", "C1"], ["R3", "C2"]]) {
    await selectElement(page, id);
    await page.getByTestId("choice-law").selectOption("effort_law");
    await setField(page, "param-effort_law", `max(-${c}.e, 100*f)`);
  }
  // The passive pulleys take power in at p2 (as in Fig. 3): swap their ports.
  for (const [id, m, swap] of [["TF1", "0.01", false], ["TF2", "-0.01", true], ["TF3", "-0.01", false], ["TF4", "0.01", true]] as const) {
    await selectElement(page, id);
    await setField(page, "param-modulus", m);
    if (swap) await page.getByTestId("swap-ports").click();
  }
  const ports = await editorState<Record<string, unknown>[]>(page, "(s) => s.doc.bonds.filter(b => b.id === 'b9' || b.id === 'b10')");
  expect(ports).toEqual([
    { id: "b9", from: "j0_1", to: "TF2", to_port: "p2" },
    { id: "b10", from: "TF2", to: "j1_4", from_port: "p1" },
  ]);

  // Model settings: 2 s.
  await page.getByTestId("canvas").click({ position: { x: 1200, y: 60 } });
  await setField(page, "field-t_end", "2");

  // Causality appears on every bond, integral everywhere; the source's stroke is at the junction.
  await waitForAnalysis(page);
  await expect(page.getByTestId("diagnostic")).toHaveCount(0);
  for (let i = 1; i <= 19; i++) {
    await expect(page.getByTestId(`bond-b${i}`)).toHaveAttribute("data-kind", "integral");
  }
  await expect(page.getByTestId("bond-b1")).toHaveAttribute("data-causality", "to");
  await expect(page.getByTestId("stroke-b1")).toBeVisible();
  await expect(page.getByTestId("bond-b2")).toHaveAttribute("data-causality", "to"); // I1 integral: stroke at the I
  await expect(page.getByTestId("bond-b7")).toHaveAttribute("data-causality", "from"); // C1 integral: stroke at the junction
  await expect(page.getByTestId("equations").locator(".katex").first()).toBeVisible();
  // The SCAP steps in order: the source's fixed causality comes first; a step selects what it stroked.
  await page.getByTestId("causality-steps").locator("summary").click();
  await expect(page.getByTestId("step-0")).toContainText("Se1");
  await page.getByTestId("step-0").click();
  expect(await editorState(page, "(s) => s.selection")).toEqual({ elements: ["Se1"], bonds: ["b1"] });

  // Run, then plot the tensions (efforts of the bonds into the strings' 1-junctions).
  await page.getByTestId("run").click();
  await expect(page.getByTestId("plots")).toHaveAttribute("data-status", "ok");
  await page.getByTestId("add-plot").click();
  const last = (await page.locator('[data-testid^="plot-"]').count()) - 1;
  await page.getByTestId(`signals-${last}`).locator("summary").click();
  await page.getByTestId(`signal-${last}-b6.e`).check();
  await page.getByTestId(`signal-${last}-b13.e`).check();
  await page.getByTestId(`signals-${last}`).locator("summary").click();
  await expect(page.getByTestId(`chart-${last}`)).toHaveAttribute("data-signals", "b6.e,b13.e");
  await expect(page.getByTestId(`chart-${last}`).locator("canvas")).toBeVisible();

  // Fig. 9: string 1 pulls in the first second, string 2 in the second, each peaking near 0.025 N, never pushing.
  const t = await editorState<{ f1max: number; f1min: number; f2max: number; f1peakT: number; f2peakT: number }>(
    page,
    `(s) => { const r = s.result; const f1 = r.series["b6.e"], f2 = r.series["b13.e"];
      const i1 = f1.indexOf(Math.max(...f1)), i2 = f2.indexOf(Math.max(...f2));
      return { f1max: f1[i1], f1min: Math.min(...f1), f2max: f2[i2], f1peakT: r.t[i1], f2peakT: r.t[i2] }; }`,
  );
  expect(t.f1max).toBeGreaterThan(0.015);
  expect(t.f1max).toBeLessThan(0.04);
  expect(t.f2max).toBeGreaterThan(0.015);
  expect(t.f1min).toBeGreaterThan(-1e-6);
  expect(t.f1peakT).toBeLessThan(1);
  expect(t.f2peakT).toBeGreaterThan(1);
  await keepScreenshot(page, "built-from-scratch.png");

  // Name the tension as an output (the 0-junction's common effort) and run again: same values.
  await page.getByTestId("signals").locator("summary").click();
  await page.getByTestId("new-signal-name").fill("F1");
  await page.getByTestId("new-signal-expression").fill("j0_1.e");
  await page.getByTestId("add-signal").click();
  await expect(page.getByTestId("output-F1")).toBeVisible();
  await page.getByTestId("run").click();
  await expect
    .poll(() => editorState<number>(page, `(s) => s.result.series.F1 ? Math.max(...s.result.series.F1.map((v, i) => Math.abs(v - s.result.series["b6.e"][i]))) : -1`))
    .toBe(0);
});
