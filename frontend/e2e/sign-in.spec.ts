/**
 * Accounts on (issue #19): a server of its own with BONDSTUDIO_AUTH=on (the default server of
 * playwright.config.ts has accounts off and stays as it is), a teacher made with
 * `bondstudio users add`. The sign-in page comes instead of the editor; a wrong password says
 * so; signed in, the editor saves a model (its POST carries the CSRF token) and the account
 * menu lists the sessions; a session revoked from another browser is signed out there; sign
 * out brings the page back.
 */
import { expect, test, type Page } from "@playwright/test";
import { keepScreenshot, openLibrary } from "./helpers";
import { startAccountsServer, type AccountsServer } from "./accountsServer";

const EMAIL = "ada@example.org";
const PASSWORD = "correct horse battery";

let server: AccountsServer | undefined;
let url = "";

test.beforeAll(async () => {
  server = await startAccountsServer("auth", [{ email: EMAIL, password: PASSWORD, role: "teacher", name: "Ada Lovelace" }]);
  url = server.url;
});

test.afterAll(() => server?.stop());

async function signIn(page: Page, password = PASSWORD): Promise<void> {
  await page.getByTestId("sign-in-email").fill(EMAIL);
  await page.getByTestId("sign-in-password").fill(password);
  await page.getByTestId("sign-in-submit").click();
}

test("sign in, save with the CSRF token, list and revoke sessions, sign out", async ({ page, browser }) => {
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.goto(url + "/");
  await expect(page.getByTestId("sign-in")).toBeVisible();
  await expect(page.getByTestId("toolbar")).toHaveCount(0); // no editor behind it
  await keepScreenshot(page, "sign-in.png");

  await signIn(page, "not the password");
  await expect(page.getByTestId("sign-in-error")).toHaveText("The e-mail or the password is wrong.");
  await expect(page.getByTestId("toolbar")).toHaveCount(0);

  await signIn(page);
  await expect(page.getByTestId("toolbar")).toBeVisible();
  await expect(page.getByTestId("account-button")).toHaveText("Ada Lovelace");
  const cookies = await page.context().cookies(url);
  const session = cookies.find((c) => c.name === "bondstudio_session");
  expect(session?.httpOnly).toBe(true);
  expect(session?.sameSite).toBe("Lax");
  expect(cookies.find((c) => c.name === "bondstudio_csrf")?.httpOnly).toBe(false);

  // A state-changing request from the editor: Save (POST /api/models, with X-CSRF-Token).
  await openLibrary(page, "string_tube_unlike");
  const saved = page.waitForRequest((r) => r.method() === "POST" && r.url().endsWith("/api/models"));
  await page.getByTestId("action-save").click();
  expect((await saved).headers()["x-csrf-token"]).toBeTruthy();
  await expect(page.getByTestId("message")).toContainText("revision 1");

  // A second browser signs in; this one lists both sessions and revokes the other.
  const other = await browser.newContext();
  const phone = await other.newPage();
  await phone.goto(url + "/");
  await signIn(phone);
  await expect(phone.getByTestId("toolbar")).toBeVisible();

  await page.getByTestId("account-button").click();
  await expect(page.getByTestId("account-role")).toHaveText("teacher");
  await page.getByTestId("account-sessions").click();
  await expect(page.getByTestId("session-row")).toHaveCount(2);
  await expect(page.locator('[data-testid="session-row"][data-current="true"]')).toContainText("This browser");
  await page.getByTestId("session-revoke").click();
  await expect(page.getByTestId("session-row")).toHaveCount(1);
  await page.keyboard.press("Escape");

  await phone.reload();
  await expect(phone.getByTestId("sign-in")).toBeVisible(); // its session was revoked
  await other.close();

  await page.getByTestId("account-button").click();
  await page.getByTestId("sign-out").click();
  await expect(page.getByTestId("sign-in")).toBeVisible();
  await page.reload();
  await expect(page.getByTestId("sign-in")).toBeVisible();
});
