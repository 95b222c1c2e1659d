import { expect, test } from "@playwright/test";
import { editorState, openLibrary, waitForAnalysis } from "./helpers";
import { signedIn, startAccountsServer, type AccountsServer } from "./accountsServer";

/**
 * Share links as capabilities, with accounts on: a server of this spec's own (BONDSTUDIO_AUTH=on,
 * a teacher and a student made with `bondstudio users add`). The teacher saves a model and makes
 * a link that expires in 7 days; the student opens it read-only, takes a copy (a model of her
 * own), and after the teacher revokes the link it opens nothing.
 */

const PASSWORD = "correct horse battery staple";
let server: AccountsServer | undefined;
let base = "";

test.beforeAll(async () => {
  server = await startAccountsServer("shares", [
    { email: "teacher@example.org", password: PASSWORD, role: "teacher" },
    { email: "ann@example.org", password: PASSWORD, role: "student" },
  ]);
  base = server.url;
});

test.afterAll(() => server?.stop());


test("a link the server makes opens read-only for another account, a copy is hers, a revoked link opens nothing", async ({ browser }) => {
  test.setTimeout(600_000); // two browsers and a server of its own on a busy machine
  const teacher = await signedIn(browser, base, "teacher@example.org", PASSWORD);
  const t = teacher.page;
  await t.goto("/");
  await expect(t.getByTestId("palette-Se")).toBeVisible();
  await openLibrary(t, "string_tube_like");
  await t.getByTestId("action-save").click();
  await expect(t.getByTestId("message")).toContainText("Saved");
  const id = await editorState<string>(t, "(s) => s.saved.id");

  await t.getByTestId("share").click();
  const dialog = t.getByTestId("share-dialog");
  await expect(dialog.getByTestId("share-links-none")).toBeVisible();
  await dialog.getByTestId("share-expiry").selectOption({ label: "expires in 7 days" });
  await dialog.getByTestId("share-make-link").click();
  const url = await dialog.getByTestId("share-url").inputValue();
  expect(url).toMatch(/#shared=[A-Za-z0-9_-]{43}$/);
  await expect(dialog.getByTestId("share-link-row")).toHaveCount(1);
  await expect(dialog.getByTestId("share-link-row")).toContainText("open until");

  // Ann is not the owner: the model's id opens nothing for her, the link does (read-only).
  const ann = await signedIn(browser, base, "ann@example.org", PASSWORD);
  expect((await ann.context.request.get(`/api/models/${id}`)).status()).toBe(404);
  const a = ann.page;
  await a.goto(url);
  await waitForAnalysis(a);
  await expect(a.getByTestId("read-only")).toBeVisible();
  expect(await editorState<string>(a, "(s) => s.doc.name")).toBe(await editorState<string>(t, "(s) => s.doc.name"));
  await a.getByTestId("take-copy").click();
  await expect(a.getByTestId("read-only")).toHaveCount(0);
  await expect.poll(() => editorState<string | null>(a, "(s) => s.saved && s.saved.id"), { timeout: 30_000 }).not.toBeNull();
  const copyId = await editorState<string>(a, "(s) => s.saved.id");
  expect(copyId).not.toBe(id);
  const hers = (await (await ann.context.request.get("/api/models")).json()) as { id: string }[];
  expect(hers.map((m) => m.id)).toEqual([copyId]);
  expect(new URL(a.url()).hash).toBe("");

  // The teacher revokes the link: opening it again is refused, saying so.
  await dialog.getByTestId("share-revoke").click();
  await expect(dialog.getByTestId("share-link-row")).toHaveAttribute("data-state", "revoked");
  await a.goto("/");
  await a.goto(url);
  await expect(a.getByTestId("message")).toContainText("revoked");
  await teacher.context.close();
  await ann.context.close();
});
