/**
 * A class's dashboard, live (issue #19): a server of its own with BONDSTUDIO_AUTH=on and a
 * teacher made with `bondstudio users add`, a teacher and a student in two browser contexts.
 * The teacher saves a model, creates a class in the Classes dialog and assigns the model as an
 * exercise; the student joins with the code (making their account), opens the exercise from
 * the Classes dialog and checks strokes with one wrong; the teacher's dashboard, open meanwhile, shows the
 * student stuck on that bond with the checker's reason, then done once it is mended.
 */
import { expect, test, type BrowserContext, type Page } from "@playwright/test";
import { editorState, keepScreenshot, openLibrary, waitForAnalysis } from "./helpers";
import { startAccountsServer, type AccountsServer } from "./accountsServer";

const EMAIL = "ada@example.org";
const PASSWORD = "correct horse battery";
const MODEL = "string_tube_unlike";
const WRONG = "b3";

let server: AccountsServer | undefined;
let url = "";

test.beforeAll(async () => {
  server = await startAccountsServer("classes", [{ email: EMAIL, password: PASSWORD, role: "teacher", name: "Ada Lovelace" }]);
  url = server.url;
});

test.afterAll(() => server?.stop());

/**
 * Every request of the context carries its session's CSRF token (as the editor's client.ts sends
 * it from the bondstudio_csrf cookie): set once the context has a session.
 */
async function sendCsrf(ctx: BrowserContext): Promise<void> {
  const csrf = (await ctx.cookies(url)).find((c) => c.name === "bondstudio_csrf")?.value;
  expect(csrf).toBeTruthy();
  await ctx.setExtraHTTPHeaders({ "X-CSRF-Token": csrf! });
}

async function editorReady(page: Page): Promise<void> {
  await page.goto(url + "/");
  await page.evaluate(() => window.localStorage.clear());
  await page.goto(url + "/");
  await expect(page.getByTestId("palette-Se")).toBeVisible();
}

test("a student's checks show on the teacher's dashboard, live", async ({ browser }) => {
  // The teacher signs in, saves a model and makes a class.
  const teacherCtx = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  const login = await teacherCtx.request.post(`${url}/api/auth/login`, { data: { email: EMAIL, password: PASSWORD } });
  expect(login.ok(), await login.text()).toBe(true);
  await sendCsrf(teacherCtx);
  const teacher = await teacherCtx.newPage();
  await editorReady(teacher);
  await openLibrary(teacher, MODEL);
  await teacher.getByTestId("action-save").click();
  await expect(teacher.getByTestId("message")).toContainText("Saved");

  await teacher.getByTestId("classes").click();
  await expect(teacher.getByTestId("new-class-form")).toBeVisible();
  await expect(teacher.getByTestId("join-form")).toHaveCount(0);
  await teacher.getByTestId("new-class-name").fill("Dynamics <b>B</b>");
  await teacher.getByTestId("new-class-create").click();
  const card = teacher.getByTestId("class");
  await expect(card.getByTestId("class-name")).toHaveText("Dynamics <b>B</b>");
  const code = (await card.getByTestId("join-code").innerText()).trim();
  expect(code).toMatch(/^[A-HJKMNP-Z2-9]{8}$/);
  await card.getByTestId("assign-title").fill("Strokes on the string tube");
  await card.getByTestId("assign-submit").click();
  await expect(card.getByTestId("assignment")).toHaveAttribute("data-kind", "exercise");
  await teacher.screenshot({ path: "test-results/screens/classes-teacher.png" });
  await card.getByTestId("open-dashboard").click();
  await expect(teacher.getByTestId("dashboard-live")).toHaveAttribute("data-state", "live");
  await expect(teacher.getByTestId("dashboard-class")).toHaveText("Dynamics <b>B</b>");

  // The student joins with the code, making their account (the answer signs them in; the code
  // typed as a student might: lower case, with a dash).
  const studentCtx = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  const typed = code.toLowerCase().slice(0, 4) + "-" + code.toLowerCase().slice(4);
  const joined = await studentCtx.request.post(`${url}/api/classes/join`, {
    data: { code: typed, email: "ann@school.test", name: "Ann <i>Lee</i>", password: PASSWORD },
  });
  expect(joined.ok(), await joined.text()).toBe(true);
  await sendCsrf(studentCtx);
  const student = await studentCtx.newPage();
  // The teacher's dashboard lists the new student, not started.
  const cell = teacher.locator('[data-testid="progress"]');
  await expect(cell).toHaveAttribute("data-status", "not-started");
  await expect(teacher.getByTestId("dashboard-row").locator("th")).toHaveText("Ann <i>Lee</i>");

  // The student opens the exercise from the Classes dialog.
  await editorReady(student);
  await student.getByTestId("classes").click();
  await expect(student.getByTestId("class-name")).toHaveText("Dynamics <b>B</b>");
  await expect(student.getByTestId("join-code")).toHaveCount(0); // a student never sees the code
  await expect(student.getByTestId("assign-form")).toHaveCount(0);
  await expect(student.getByTestId("open-dashboard")).toHaveCount(0);
  await student.screenshot({ path: "test-results/screens/classes-student.png" });
  await student.getByTestId("open-assignment").click();
  await waitForAnalysis(student);
  await expect(student.getByTestId("exercise")).toHaveAttribute("data-solving", "true");
  expect(await editorState<boolean>(student, "(s) => s.readOnly")).toBe(true);
  const model = (await (await studentCtx.request.get(`${url}/api/library/${MODEL}`)).json()) as unknown;
  const analysis = await (await studentCtx.request.post(`${url}/api/analyze`, { data: { model } })).json();
  const answer = analysis.causality as Record<string, "from" | "to">;
  for (const [b, end] of Object.entries(answer)) {
    const placed = b === WRONG ? (end === "to" ? "from" : "to") : end;
    await student.getByTestId(`bond-end-${b}-${placed}`).click();
    await expect(student.getByTestId(`bond-${b}`)).toHaveAttribute("data-causality", placed);
  }
  await student.getByTestId("exercise-check").click();
  await expect(student.getByTestId("exercise-submitted")).toBeVisible();
  await expect(student.getByTestId(`check-${WRONG}`)).toBeVisible();
  const reason = (await student.getByTestId(`check-${WRONG}`).innerText()).replace(/^b3\s*/, "").trim();

  // The teacher's dashboard, without a reload: stuck on b3, with the checker's reason.
  await expect(cell).toHaveAttribute("data-status", "stuck");
  await expect(cell).toHaveAttribute("data-bond", WRONG);
  await expect(cell).toContainText(reason);
  await expect(teacher.getByTestId("common-wrong")).toHaveAttribute("data-bond", WRONG);
  await expect(teacher.getByTestId("common-wrong")).toHaveAttribute("data-students", "1");
  await keepScreenshot(teacher, "class-dashboard.png");
  await teacher.setViewportSize({ width: 1024, height: 768 });
  await expect(teacher.getByTestId("dashboard-table")).toBeVisible();
  const box = await teacher.getByTestId("dashboard").boundingBox();
  expect(box && box.x >= 0 && box.x + box.width <= 1024 && box.y + box.height <= 768).toBe(true); // nothing off the screen
  await teacher.setViewportSize({ width: 1280, height: 720 });

  // Mended and checked again: done.
  await student.getByTestId(`bond-end-${WRONG}-${answer[WRONG]}`).click();
  await student.getByTestId("exercise-check").click();
  await expect(student.getByTestId("exercise-score")).toHaveText("All strokes right.");
  await expect(cell).toHaveAttribute("data-status", "done");
  await expect(teacher.getByTestId("exercise-counts")).toHaveAttribute("data-done", "1");
  await expect(teacher.locator("img")).toHaveCount(0);

  await studentCtx.close();
  await teacherCtx.close();
});
