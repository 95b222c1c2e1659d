/**
 * Following the teacher live (issue #19): a server of its own with BONDSTUDIO_AUTH=on, a
 * teacher made with `bondstudio users add`, a class, two students who joined it with its code
 * (each a new account), in three browser contexts. The teacher goes live and opens a model; the
 * students, following, get it read-only; the teacher's slider moves and step player steps show
 * in both students' editors; a student who leaves and comes back gets the latest state; a private
 * copy is editable and follows no more.
 */
import { expect, test, type APIRequestContext, type BrowserContext, type Page } from "@playwright/test";
import { editorState, keepScreenshot, openLibrary } from "./helpers";
import { startAccountsServer, type AccountsServer } from "./accountsServer";

const EMAIL = "grace@example.org";
const PASSWORD = "correct horse battery";
const MODEL = "active_prosthesis";

let server: AccountsServer | undefined;
let url = "";

test.beforeAll(async () => {
  server = await startAccountsServer("follow", [{ email: EMAIL, password: PASSWORD, role: "teacher", name: "Grace Hopper" }]);
  url = server.url;
});

test.afterAll(() => server?.stop());

/** A POST from a context's own cookies, with its CSRF token. */
async function post(ctx: BrowserContext, request: APIRequestContext, path: string, body: unknown) {
  const csrf = (await ctx.cookies(url)).find((c) => c.name === "bondstudio_csrf")?.value;
  const answer = await request.post(`${url}${path}`, { data: body, headers: csrf ? { "X-CSRF-Token": csrf } : {} });
  expect(answer.ok(), await answer.text()).toBe(true);
  return answer.json();
}

async function sliderPosition(page: Page, name: string): Promise<string> {
  return page.getByTestId(`slider-${name}`).inputValue();
}

test("two students' sliders and step player follow the teacher's", async ({ browser }) => {
  const teacherCtx = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  await post(teacherCtx, teacherCtx.request, "/api/auth/login", { email: EMAIL, password: PASSWORD });
  const klass = await post(teacherCtx, teacherCtx.request, "/api/classes", { name: "Dynamics, group B" });

  const students: { ctx: BrowserContext; page: Page; name: string }[] = [];
  for (const name of ["Ann Lee", "Bob Kay"]) {
    const ctx = await browser.newContext({ viewport: { width: 1280, height: 720 } });
    const email = `${name.split(" ")[0].toLowerCase()}@school.test`;
    await post(ctx, ctx.request, "/api/classes/join", { code: klass.join_code, email, name, password: PASSWORD });
    students.push({ ctx, page: await ctx.newPage(), name });
  }

  // The teacher opens a model and goes live.
  const teacher = await teacherCtx.newPage();
  await teacher.goto(url + "/");
  await openLibrary(teacher, MODEL);
  await teacher.getByTestId("classes").click();
  const card = teacher.locator(`[data-testid="class"][data-class-id="${klass.id}"]`);
  await card.getByTestId("go-live").click();
  await expect(card.getByTestId("go-live")).toHaveAttribute("aria-pressed", "true");
  await teacher.keyboard.press("Escape");
  await expect(teacher.getByTestId("classes-dialog")).toHaveCount(0);
  await expect(teacher.getByTestId("live-bar")).toHaveAttribute("data-status", "open");
  await expect(teacher.getByTestId("live-class")).toHaveText("Dynamics, group B");

  // The students follow, Ann from her Classes, Bob from a link the teacher gives
  // (#follow=<class id>): the model opens read-only.
  await students[0].page.goto(`${url}/`);
  await students[0].page.getByTestId("classes").click();
  await students[0].page.getByTestId("follow-class").click();
  await students[0].page.keyboard.press("Escape");
  await students[1].page.goto(`${url}/#follow=${klass.id}`);
  for (const s of students) {
    await expect(s.page.getByTestId("follow-banner")).toHaveAttribute("data-status", "open");
    await expect(s.page.getByTestId("follow-teacher")).toHaveText("Grace Hopper");
    await expect(s.page.getByTestId("doc-name")).toContainText(await teacher.getByTestId("doc-name").innerText());
    expect(await editorState<boolean>(s.page, "(s) => s.readOnly")).toBe(true);
    // one read-only badge: the follow banner's (Share's "Read-only · Make a copy" is hidden)
    await expect(s.page.getByTestId("read-only")).toHaveCount(0);
  }

  // The teacher pulls a slider: both students' sliders follow, to the same position.
  const slider = teacher.getByTestId("slider-JA");
  await slider.scrollIntoViewIfNeeded();
  const start = await sliderPosition(teacher, "JA");
  for (const to of [200, 420, 650]) await slider.fill(String(to));
  const moved = await sliderPosition(teacher, "JA");
  expect(moved).not.toBe(start);
  const value = await editorState<number>(teacher, "(s) => s.doc.parameters.JA.value");
  for (const s of students) {
    await expect(s.page.getByTestId("slider-JA")).toHaveValue(moved);
    expect(await editorState<number>(s.page, "(s) => s.doc.parameters.JA.value")).toBeCloseTo(value, 12);
  }

  // The teacher steps through causality: the students' step players show the same step.
  await teacher.getByTestId("causality-steps").locator("summary").click();
  await teacher.getByTestId("step-next").click();
  await teacher.getByTestId("step-next").click();
  await expect(teacher.getByTestId("step-player")).toHaveAttribute("data-step", "1");
  for (const s of students) {
    await expect(s.page.getByTestId("step-player")).toHaveAttribute("data-step", "1");
    await expect(s.page.getByTestId("step-counter")).toHaveText(await teacher.getByTestId("step-counter").innerText());
  }

  // The 3D view's time (the plots' cursor): the teacher's moves the students'.
  await teacher.evaluate(() => (window as unknown as { bondstudio: { store: { set(p: object): void } } }).bondstudio.store.set({ cursorTime: 0.25, cursorSource: "viewer" }));
  for (const s of students) await expect.poll(() => editorState<number | null>(s.page, "(s) => s.cursorTime")).toBe(0.25);

  const ann = students[0].page;
  await ann.getByTestId("parameters").scrollIntoViewIfNeeded();
  await keepScreenshot(ann, "follow-teacher.png");

  // Ann leaves; the teacher moves on; Ann follows again and gets the latest state.
  await ann.getByTestId("follow-leave").click();
  await expect(ann.getByTestId("follow-banner")).toHaveCount(0);
  await expect(ann.getByTestId("read-only")).toHaveCount(1); // (the model stays, read-only: Share's badge again)
  await slider.fill("100");
  await teacher.getByTestId("step-next").click();
  const latest = await sliderPosition(teacher, "JA");
  await expect(students[1].page.getByTestId("slider-JA")).toHaveValue(latest);
  await expect(ann.getByTestId("slider-JA")).toHaveValue(moved); // (not following: unchanged)
  await ann.goto(`${url}/`);
  await ann.goto(`${url}/#follow=${klass.id}`);
  await expect(ann.getByTestId("follow-banner")).toHaveAttribute("data-status", "open");
  await expect(ann.getByTestId("slider-JA")).toHaveValue(latest);
  await expect(ann.getByTestId("step-player")).toHaveAttribute("data-step", "2");

  // Bob takes a private copy: editable, and the teacher's next move no longer reaches it.
  const bob = students[1].page;
  await bob.getByTestId("follow-copy").click();
  await expect(bob.getByTestId("follow-banner")).toHaveCount(0);
  expect(await editorState<boolean>(bob, "(s) => !!s.readOnly")).toBe(false);
  await slider.fill("500");
  const last = await sliderPosition(teacher, "JA");
  await expect(ann.getByTestId("slider-JA")).toHaveValue(last);
  await expect(bob.getByTestId("slider-JA")).toHaveValue(latest);

  // The teacher ends the session: Ann's banner says so.
  await teacher.getByTestId("live-end").click();
  await expect(ann.getByTestId("follow-banner")).toHaveAttribute("data-ended", "true");

  // An assignment the teacher opens from the class: its toolbar has Go live, and Ann follows it.
  const doc = await editorState<object>(teacher, "(s) => s.doc");
  const saved = await post(teacherCtx, teacherCtx.request, "/api/models", { model: { ...doc, name: "Prosthesis, week 3" } });
  await post(teacherCtx, teacherCtx.request, `/api/classes/${klass.id}/assignments`, { model_id: saved.id, kind: "model", title: "Week 3" });
  await teacher.getByTestId("classes").click();
  await teacher.getByTestId("open-assignment").click();
  await expect(teacher.getByTestId("classes-dialog")).toHaveCount(0);
  await teacher.getByTestId("toolbar").getByTestId("go-live").click();
  await expect(teacher.getByTestId("live-bar")).toHaveAttribute("data-status", "open");
  await expect(ann.getByTestId("follow-banner")).toHaveAttribute("data-ended", "false");
  await expect(ann.getByTestId("doc-name")).toContainText("Prosthesis, week 3");
  await teacher.getByTestId("live-end").click();

  for (const c of [teacherCtx, ...students.map((s) => s.ctx)]) await c.close();
});
