import { expect, test, type Page } from "@playwright/test";
import { drawTwoEffortsOnAJunction, editorState, keepScreenshot, openFresh, openLibrary, waitForAnalysis } from "./helpers";

interface Step {
  index: number;
  rule: string;
  element?: string | null;
  reason: string;
  bonds: { bond: string; stroke: string; via?: string | null }[];
}

/** The ids of the bonds (or elements) the canvas shows highlighted / with a stroke. */
async function ids(page: Page, selector: string, prefix: string): Promise<string[]> {
  const found = await page.locator(selector).evaluateAll((els) => els.map((e) => e.getAttribute("data-testid") ?? ""));
  return found.map((t) => t.slice(prefix.length)).sort();
}

test("the step player replays SCAP on the string-tube model: each step's bonds are the API's", async ({ page, request }) => {
  await openFresh(page);
  await openLibrary(page, "string_tube_unlike");
  const model = await (await request.get("/api/library/string_tube_unlike")).json();
  const analysis = await (await request.post("/api/analyze", { data: { model } })).json();
  const steps = analysis.steps as Step[];
  expect(steps.length).toBeGreaterThan(1);

  await page.getByTestId("causality-steps").locator("summary").click();
  await expect(page.getByTestId("step-counter")).toHaveText(`${steps.length} steps`);
  const placed = new Map<string, string>();
  for (const step of steps) {
    await page.getByTestId("step-next").click();
    await expect(page.getByTestId("step-player")).toHaveAttribute("data-step", String(step.index));
    await expect(page.getByTestId("step-counter")).toHaveText(`step ${step.index + 1} of ${steps.length}`);
    await expect(page.getByTestId("step-sentence")).toContainText(step.reason);
    for (const f of step.bonds) if (!placed.has(f.bond)) placed.set(f.bond, f.stroke);
    // The bonds this step forced are highlighted, and only they.
    expect(await ids(page, '[data-testid^="bond-"][data-highlight="true"]', "bond-")).toEqual(step.bonds.map((f) => f.bond).sort());
    // The step's element is highlighted.
    if (step.element) await expect(page.getByTestId(`element-${step.element}`)).toHaveAttribute("data-highlight", "true");
    // The strokes so far are drawn, at the ends SCAP put them; later ones are not drawn yet.
    for (const [bond, end] of placed) await expect(page.getByTestId(`bond-${bond}`)).toHaveAttribute("data-causality", end);
    const stroked = await ids(page, '[data-testid^="bond-"]:not([data-causality="none"])', "bond-");
    expect(stroked).toEqual([...placed.keys()].sort());
    if (step.index === 1) await keepScreenshot(page, "step-player.png");
  }
  await expect(page.getByTestId("step-next")).toBeDisabled();
  // Back one step: the last step's own strokes disappear again.
  await page.getByTestId("step-prev").click();
  await expect(page.getByTestId("step-player")).toHaveAttribute("data-step", String(steps.length - 2));
  const lastOnly = steps[steps.length - 1].bonds.map((f) => f.bond).filter((b) => !steps.slice(0, -1).some((s) => s.bonds.some((f) => f.bond === b)));
  for (const b of lastOnly) await expect(page.getByTestId(`bond-${b}`)).toHaveAttribute("data-causality", "none");
  // Play runs to the end by itself.
  await page.getByTestId("step-first").click();
  await expect(page.getByTestId("step-player")).toHaveAttribute("data-step", "-1");
  await page.getByTestId("step-play").click();
  await expect(page.getByTestId("step-player")).toHaveAttribute("data-step", String(steps.length - 1), { timeout: 20_000 });
  // Closing the player shows the whole analysis again.
  await page.getByTestId("causality-steps").locator("summary").click();
  for (const [bond, end] of Object.entries(analysis.causality as Record<string, string>)) {
    await expect(page.getByTestId(`bond-${bond}`)).toHaveAttribute("data-causality", end);
  }
  expect(await page.locator('[data-highlight="true"]').count()).toBe(0);
});

test("derivative causality: the player offers the server's fix, applied and undone as one edit", async ({ page }) => {
  await openFresh(page);
  await openLibrary(page, "string_tube_unlike_rigid");
  await expect(page.locator('[data-testid="diagnostic"][data-code="derivative-causality"]')).toContainText("JP");
  const before = await editorState<number>(page, "(s) => s.doc.elements.length");
  await page.getByTestId("causality-steps").locator("summary").click();
  const fix = page.getByTestId("fix-0");
  await expect(fix).toContainText("Add a compliance before JP");
  await expect(fix).toContainText("resolves");
  await fix.click();
  await waitForAnalysis(page);
  await expect(page.locator('[data-testid="diagnostic"][data-code="derivative-causality"]')).toHaveCount(0);
  expect(await editorState<number>(page, "(s) => s.doc.elements.length")).toBe(before + 2);
  await expect(page.getByTestId("element-C1")).toBeVisible();
  expect(await editorState<string>(page, "(s) => s.undoLabel")).toBe("Fix: Add a compliance before JP");
  await keepScreenshot(page, "fix-applied.png");
  await page.getByTestId("action-undo").click();
  await waitForAnalysis(page);
  expect(await editorState<number>(page, "(s) => s.doc.elements.length")).toBe(before);
  await expect(page.locator('[data-testid="diagnostic"][data-code="derivative-causality"]')).toContainText("JP");
});

test("equations traced: a term lights up its bonds and elements; a bond lists the equations that use it", async ({ page, request }) => {
  await openFresh(page);
  await openLibrary(page, "string_tube_unlike");
  const model = await (await request.get("/api/library/string_tube_unlike")).json();
  const analysis = await (await request.post("/api/analyze", { data: { model } })).json();
  const eq = (analysis.equations as { state: string; terms: { bonds: string[]; elements: string[] }[] }[]).find((e) => e.state === "JA.p")!;
  expect(eq.terms.length).toBeGreaterThan(1);
  for (const [i, term] of eq.terms.entries()) {
    await page.getByTestId(`term-JA.p-${i}`).click();
    expect(await ids(page, '[data-testid^="bond-"][data-highlight="true"]', "bond-")).toEqual([...term.bonds].sort());
    expect(await ids(page, '[data-testid^="element-"][data-highlight="true"]', "element-")).toEqual([...term.elements].sort());
    if (i === 1) await keepScreenshot(page, "equation-term.png");
  }
  // Clicking the active term again clears the highlight.
  await page.getByTestId(`term-JA.p-${eq.terms.length - 1}`).click();
  expect(await page.locator('[data-highlight="true"]').count()).toBe(0);

  // A bond under the pointer lists the equations using it, and marks them.
  const bond = eq.terms[1].bonds[0];
  const using = (analysis.equations as { state: string; bonds: string[] }[]).filter((e) => e.bonds.includes(bond)).map((e) => e.state);
  await page.getByTestId(`bond-${bond}`).locator("path").first().hover({ force: true });
  await expect(page.getByTestId("bond-uses")).toHaveAttribute("data-bond", bond);
  await expect(page.getByTestId("bond-uses")).toHaveAttribute("data-states", using.join(","));
  // Selecting it marks them in the list.
  await page.getByTestId(`bond-${bond}`).locator("path").first().click({ force: true });
  await expect.poll(() => editorState<string[]>(page, "(s) => s.selection.bonds")).toEqual([bond]);
  for (const s of using) await expect(page.getByTestId(`traced-${s}`)).toHaveAttribute("data-uses-bond", "true");
  await expect(page.locator('[data-uses-bond="true"]')).toHaveCount(using.length);
});

test("exercise: a teacher marks the model, a student places the strokes by hand, one wrong stroke is marked with the server's reason", async ({ page, request }) => {
  await openFresh(page);
  await openLibrary(page, "string_tube_unlike");
  // The teacher marks it as an exercise and saves it.
  await page.getByTestId("exercise-flag").check();
  expect(await editorState<boolean>(page, "(s) => s.doc.layout.exercise")).toBe(true);
  await page.getByTestId("action-save").click();
  await expect(page.getByTestId("message")).toContainText("Saved");
  const id = await editorState<string>(page, "(s) => s.saved.id");

  // A student opens it: no strokes shown, none to give the answer away.
  await page.getByTestId("new").click();
  await page.getByTestId("open").click();
  await page.getByTestId(`saved-${id}`).click();
  await waitForAnalysis(page);
  await expect(page.getByTestId("exercise")).toHaveAttribute("data-solving", "true");
  const model = await (await request.get(`/api/models/${id}`)).json();
  const answer = (await (await request.post("/api/analyze", { data: { model: model.document } })).json()).causality as Record<string, "from" | "to">;
  const bonds = Object.keys(answer);
  for (const b of bonds) await expect(page.getByTestId(`bond-${b}`)).toHaveAttribute("data-causality", "none");
  await expect(page.getByTestId("causality-steps")).toHaveCount(0);
  // The state equations follow from the strokes: hidden too.
  await expect(page.getByTestId("equations")).toHaveAttribute("data-hidden", "exercise");
  await expect(page.locator('[data-testid="equations"] .katex')).toHaveCount(0);


  // Every stroke placed right but one, by clicking bond ends; a second click takes one away again.
  const wrongBond = "b5";
  const strokes: Record<string, "from" | "to"> = {};
  for (const b of bonds) {
    const end = b === wrongBond ? (answer[b] === "to" ? "from" : "to") : answer[b];
    strokes[b] = end;
    await page.getByTestId(`bond-end-${b}-${end}`).click();
    await expect(page.getByTestId(`bond-${b}`)).toHaveAttribute("data-causality", end);
  }
  await page.getByTestId(`bond-end-b1-${answer.b1}`).click();
  await expect(page.getByTestId("bond-b1")).toHaveAttribute("data-causality", "none");
  await page.getByTestId(`bond-end-b1-${answer.b1}`).click();
  await expect(page.getByTestId("bond-b1")).toHaveAttribute("data-causality", answer.b1);

  // Projected in presenter mode, the exercise stays an exercise: its panel is there with the
  // strokes placed so far, SCAP's own and the equations stay hidden; back in the editor, it goes on.
  await page.getByTestId("presenter").click();
  await expect(page.getByTestId("presenter-layout")).toBeVisible();
  await expect(page.locator('[data-testid="panel-equations"] [data-testid="exercise"]')).toHaveAttribute("data-solving", "true");
  for (const b of bonds) await expect(page.getByTestId(`bond-${b}`)).toHaveAttribute("data-causality", strokes[b]);
  await expect(page.getByTestId("equations")).toHaveAttribute("data-hidden", "exercise");
  await page.getByTestId("presenter").click();
  await expect(page.getByTestId("presenter-layout")).toHaveCount(0);
  await expect(page.getByTestId("exercise")).toHaveAttribute("data-solving", "true");
  for (const b of bonds) await expect(page.getByTestId(`bond-${b}`)).toHaveAttribute("data-causality", strokes[b]);
  // The inspector of a selected bond does not give the answer away either (presenter mode
  // dropped the selection: select the bond again, without a click that would place a stroke).
  await page.evaluate(() =>
    (window as unknown as { bondstudio: { store: { select(s: { elements: string[]; bonds: string[] }): void } } }).bondstudio.store.select({ elements: [], bonds: ["b1"] }),
  );
  await expect(page.getByTestId("bond-causality")).toContainText("Exercise");

  await page.getByTestId("exercise-check").click();
  await expect(page.getByTestId("exercise-score")).toHaveAttribute("data-correct", String(bonds.length - 1));
  const server = await (await request.post("/api/classroom/check", { data: { model: model.document, strokes } })).json();
  const reason = server.checks.find((c: { bond: string }) => c.bond === wrongBond).reason as string;
  expect(reason).toMatch(/^not at /);
  await expect(page.getByTestId(`check-${wrongBond}`)).toContainText(reason);
  await expect(page.locator('[data-testid^="check-"]')).toHaveCount(1);
  await expect(page.getByTestId(`bond-${wrongBond}`)).toHaveAttribute("data-mark", "wrong");
  await expect(page.getByTestId(`mark-${wrongBond}`)).toBeVisible();
  await keepScreenshot(page, "exercise.png");

  // Mending it: the mark goes; checked again, all right.
  await page.getByTestId(`bond-end-${wrongBond}-${answer[wrongBond]}`).click();
  await expect(page.getByTestId(`mark-${wrongBond}`)).toHaveCount(0);
  await page.getByTestId("exercise-check").click();
  await expect(page.getByTestId("exercise-score")).toHaveText("All strokes right.");
  // The answer: SCAP's strokes again.
  await page.getByTestId("exercise-answer").click();
  await expect(page.getByTestId("exercise")).toHaveAttribute("data-solving", "false");
  await expect(page.getByTestId("causality-steps")).toBeVisible();
  await expect(page.getByTestId("equations")).not.toHaveAttribute("data-hidden", "exercise");
  await expect(page.locator('[data-testid="equations"] .katex').first()).toBeVisible();
});

test("a causal conflict is the player's last step, its culprits lit; the resistor fix mends it as one undo step", async ({ page }) => {
  await openFresh(page);
  await drawTwoEffortsOnAJunction(page);
  await waitForAnalysis(page);
  const conflict = await editorState<{ bonds: string[]; elements: string[] }>(page, '(s) => s.analysis.diagnostics.find((d) => d.code === "causal-conflict")');
  await page.getByTestId("causality-steps").locator("summary").click();
  // Step to the conflict.
  // After the procedure's own steps, the conflict (the first diagnostic the player shows).
  const k = await editorState<number>(page, "(s) => s.analysis.steps.length");
  for (let i = 0; i <= k; i++) await page.getByTestId("step-next").click();
  await expect(page.getByTestId("step-sentence")).toHaveAttribute("data-rule", "conflict");
  await expect(page.getByTestId("step-sentence")).toContainText("two efforts");
  expect(await ids(page, '[data-testid^="bond-"][data-highlight="true"]', "bond-")).toEqual([...conflict.bonds].sort());
  for (const e of conflict.elements) await expect(page.getByTestId(`element-${e}`)).toHaveAttribute("data-highlight", "true");
  await keepScreenshot(page, "step-conflict.png");

  const fix = page.locator('[data-testid^="fix-"]', { hasText: "Insert R" }).first();
  await expect(fix).toContainText("resolves");
  const before = await editorState<number>(page, "(s) => s.doc.elements.length");
  await fix.click();
  await waitForAnalysis(page);
  await expect(page.locator('[data-testid="diagnostic"][data-code="causal-conflict"]')).toHaveCount(0);
  expect(await editorState<number>(page, "(s) => s.doc.elements.length")).toBe(before + 2);
  await page.getByTestId("action-undo").click();
  await waitForAnalysis(page);
  expect(await editorState<number>(page, "(s) => s.doc.elements.length")).toBe(before);
  await expect(page.locator('[data-testid="diagnostic"][data-code="causal-conflict"]').first()).toBeVisible();
});
