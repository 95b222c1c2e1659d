// @vitest-environment jsdom
/**
 * Accounts in the editor: every state-changing request carries the CSRF token from the cookie
 * (and a GET does not); the sign-in page replaces the editor when accounts are on and nobody is
 * signed in, says what went wrong (a 429 says when to retry), shows the editor once signed in and
 * again the page after a 401 not-signed-in; with accounts off nothing of it shows; hostile names
 * are text.
 */
import { act, cleanup, fireEvent, render, screen, waitFor } from "@testing-library/react";
import { afterEach, beforeEach, describe, expect, it, vi } from "vitest";
import { csrfToken, request, requestHeaders } from "../api/client";
import { AccountMenu, SignInGate, signInError } from "./SignIn";
import { ApiError } from "../api/client";

type Call = { url: string; method: string; headers: Record<string, string>; body?: string };
let calls: Call[] = [];
let answers: Record<string, (call: Call) => Response>;

const json = (status: number, data: unknown) => new Response(JSON.stringify(data), { status, headers: { "Content-Type": "application/json" } });

beforeEach(() => {
  calls = [];
  answers = {};
  vi.stubGlobal(
    "fetch",
    vi.fn(async (url: string, init: RequestInit) => {
      const call = { url, method: init.method ?? "GET", headers: (init.headers ?? {}) as Record<string, string>, body: init.body as string | undefined };
      calls.push(call);
      const answer = answers[`${call.method} ${url}`];
      return answer ? answer(call) : json(404, { detail: [{ code: "not-found", message: "no" }] });
    }),
  );
  document.cookie = "bondstudio_csrf=; expires=Thu, 01 Jan 1970 00:00:00 GMT; path=/";
});
afterEach(() => {
  cleanup();
  vi.unstubAllGlobals();
});

describe("the CSRF header", () => {
  it("reads the token from the cookie among others", () => {
    expect(csrfToken("a=1; bondstudio_csrf=tok-en_1; b=2")).toBe("tok-en_1");
    expect(csrfToken("xbondstudio_csrf=no; a=1")).toBeUndefined();
    expect(csrfToken("")).toBeUndefined();
    expect(csrfToken("bondstudio_csrf=")).toBeUndefined();
  });

  it("goes on every POST, PUT, PATCH and DELETE, never on a GET", () => {
    const cookies = "bondstudio_csrf=T0K";
    for (const m of ["POST", "PUT", "PATCH", "DELETE", "post"]) expect(requestHeaders(m, true, cookies)["X-CSRF-Token"]).toBe("T0K");
    expect(requestHeaders("GET", false, cookies)).toEqual({});
    expect(requestHeaders("POST", false, "")).toEqual({}); // accounts off: no cookie, no header
  });

  it("is sent by request() from document.cookie", async () => {
    document.cookie = "bondstudio_csrf=from-cookie; path=/";
    answers["POST /api/models"] = () => json(201, { id: "m1" });
    answers["GET /api/models"] = () => json(200, []);
    await request("POST", "/api/models", { model: {} });
    await request("GET", "/api/models");
    expect(calls[0].headers["X-CSRF-Token"]).toBe("from-cookie");
    expect(calls[0].headers["Content-Type"]).toBe("application/json");
    expect(calls[1].headers["X-CSRF-Token"]).toBeUndefined();
  });
});

const TEACHER = { id: "u1", email: "t@example.org", name: "<img src=x onerror=alert(1)>", role: "teacher" as const };

function Editor() {
  return (
    <div data-testid="editor">
      editor <AccountMenu />
    </div>
  );
}

describe("the sign-in gate", () => {
  it("shows the editor and no account menu with accounts off", async () => {
    answers["GET /api/auth/me"] = () => json(200, { auth: false, user: { id: "local", email: "", name: "you", role: "admin" }, csrf: null });
    render(<SignInGate><Editor /></SignInGate>);
    await screen.findByTestId("editor");
    expect(screen.queryByTestId("sign-in")).toBeNull();
    expect(screen.queryByTestId("account-button")).toBeNull();
  });

  it("signs in, shows the account menu, and comes back on a 401", async () => {
    answers["GET /api/auth/me"] = () => json(200, { auth: true, user: null, csrf: null });
    let attempts = 0;
    answers["POST /api/auth/login"] = (call) => {
      attempts++;
      const body = JSON.parse(call.body ?? "{}") as { password: string };
      if (attempts === 2) return json(429, { detail: [{ code: "too-many-logins", message: "too many", hint: "wait 17 s and try again" }] });
      if (body.password !== "right password") return json(401, { detail: [{ code: "wrong-login", message: "the e-mail or the password is wrong" }] });
      return json(200, { auth: true, user: TEACHER, csrf: "c" });
    };
    render(<SignInGate><Editor /></SignInGate>);
    await screen.findByTestId("sign-in");
    expect(screen.queryByTestId("editor")).toBeNull();
    const fill = (password: string) => {
      fireEvent.change(screen.getByTestId("sign-in-email"), { target: { value: "t@example.org" } });
      fireEvent.change(screen.getByTestId("sign-in-password"), { target: { value: password } });
      fireEvent.submit(screen.getByTestId("sign-in"));
    };
    fill("wrong password");
    expect((await screen.findByTestId("sign-in-error")).textContent).toBe("The e-mail or the password is wrong.");
    fill("right password");
    await waitFor(() => expect(screen.getByTestId("sign-in-error").textContent).toContain("Try again in 17 s"));
    fill("right password");
    await screen.findByTestId("editor");
    expect(JSON.parse(calls.filter((c) => c.url === "/api/auth/login")[2].body ?? "{}")).toEqual({ email: "t@example.org", password: "right password" });
    const button = screen.getByTestId("account-button");
    expect(button.textContent).toBe(TEACHER.name); // as text
    expect(document.querySelector("img")).toBeNull();
    fireEvent.click(button);
    expect(screen.getByTestId("account-role").textContent).toBe("teacher");
    // the session ends elsewhere: the next 401 brings the page back
    answers["GET /api/elements"] = () => json(401, { detail: [{ code: "not-signed-in", message: "sign in first" }] });
    await act(async () => {
      await request("GET", "/api/elements").catch(() => undefined);
    });
    await screen.findByTestId("sign-in");
  });

  it("signs out", async () => {
    answers["GET /api/auth/me"] = () => json(200, { auth: true, user: TEACHER, csrf: "c" });
    answers["POST /api/auth/logout"] = () => new Response(null, { status: 204 });
    render(<SignInGate><Editor /></SignInGate>);
    fireEvent.click(await screen.findByTestId("account-button"));
    fireEvent.click(screen.getByTestId("sign-out"));
    await screen.findByTestId("sign-in");
    expect(calls.some((c) => c.method === "POST" && c.url === "/api/auth/logout")).toBe(true);
  });

  it("lets a new student join a class with its code, which signs them in", async () => {
    let signedIn = false;
    answers["GET /api/auth/me"] = () => json(200, { auth: true, user: signedIn ? { ...TEACHER, role: "student" } : null, csrf: null });
    answers["POST /api/classes/join"] = (call) => {
      const body = JSON.parse(call.body ?? "{}") as Record<string, string>;
      if (body.code !== "ABCD2345") return json(404, { detail: [{ code: "not-found", message: "no class has this join code", field: "code" }] });
      signedIn = true;
      return json(200, { id: "c1", name: "Mechatronics", join_code: null, role: "student", teacher: "T", members: 1 });
    };
    render(<SignInGate><Editor /></SignInGate>);
    fireEvent.click(await screen.findByTestId("sign-in-join"));
    const fill = (code: string) => {
      fireEvent.change(screen.getByTestId("join-code-input"), { target: { value: code } });
      fireEvent.change(screen.getByTestId("join-email"), { target: { value: "s@example.org" } });
      fireEvent.change(screen.getByTestId("join-name"), { target: { value: "Sam" } });
      fireEvent.change(screen.getByTestId("join-password"), { target: { value: "a long password" } });
      fireEvent.submit(screen.getByTestId("join-form"));
    };
    fill("WRONG999");
    expect((await screen.findByTestId("join-error")).textContent).toContain("no class has this join code");
    expect(screen.queryByTestId("editor")).toBeNull();
    fill("ABCD2345");
    await screen.findByTestId("editor");
    const join = calls.filter((c) => c.url === "/api/classes/join").at(-1);
    expect(JSON.parse(join?.body ?? "{}")).toEqual({ code: "ABCD2345", email: "s@example.org", name: "Sam", password: "a long password" });
  });

  it("says a network failure is one", () => {
    expect(signInError(new TypeError("fetch failed"))).toMatch(/cannot be reached/);
    expect(signInError(new ApiError(429, [{ code: "too-many-logins", message: "m", severity: "error", hint: null }] as never))).toBe(
      "Too many sign-in attempts. Try again in 60 s.",
    );
  });
});
