// @vitest-environment jsdom
/**
 * A share link for someone not signed in (backend api/share_pass.py): while the page's address is
 * a share link's (`#shared=<token>`), every request carries its token in X-BondStudio-Share and
 * the live channel offers it as a subprotocol; the sign-in gate shows the editor instead of the
 * sign-in page, with Sign in on the toolbar (and Back to the shared model on that page); "Take a
 * copy" explains that a copy needs an account and offers Sign in or Download.
 */
import { cleanup, fireEvent, render, screen } from "@testing-library/react";
import { afterEach, beforeEach, describe, expect, it, vi } from "vitest";
import { request, requestHeaders, shareProtocols, shareToken } from "../api/client";
import { EditorStore } from "../core/store";
import { AccountMenu, SignInGate } from "./SignIn";
import { SignInToCopy } from "./SignInToCopy";

const TOKEN = "aB3_-".repeat(8) + "xyz"; // 43 characters, as the server makes them
type Call = { url: string; method: string; headers: Record<string, string> };
let calls: Call[] = [];
let me: unknown;

const json = (status: number, data: unknown) => new Response(JSON.stringify(data), { status, headers: { "Content-Type": "application/json" } });

beforeEach(() => {
  calls = [];
  me = { auth: true, user: null, csrf: null };
  vi.stubGlobal(
    "fetch",
    vi.fn(async (url: string, init: RequestInit) => {
      calls.push({ url, method: init.method ?? "GET", headers: (init.headers ?? {}) as Record<string, string> });
      if (url === "/api/auth/me") return json(200, me);
      return json(200, {});
    }),
  );
  window.history.replaceState(null, "", `/#shared=${TOKEN}`);
});
afterEach(() => {
  cleanup();
  vi.unstubAllGlobals();
  window.history.replaceState(null, "", "/");
});

describe("the share link's token", () => {
  it("is read from the address only when it is a share link's", () => {
    expect(shareToken(`#shared=${TOKEN}`)).toBe(TOKEN);
    expect(shareToken("#shared=short")).toBeUndefined(); // not a token
    expect(shareToken("#doc=abc")).toBeUndefined();
    expect(shareToken("#model=m1")).toBeUndefined();
    expect(shareToken("")).toBeUndefined();
    expect(shareProtocols(`#shared=${TOKEN}`)).toEqual(["bondstudio.share", `bondstudio.share.${TOKEN}`]);
    expect(shareProtocols("")).toEqual([]);
  });

  it("goes on every request while the page is the link's, and on none after", async () => {
    expect(requestHeaders("POST", true, "", `#shared=${TOKEN}`)["X-BondStudio-Share"]).toBe(TOKEN);
    expect(requestHeaders("GET", false, "", `#shared=${TOKEN}`)).toEqual({ "X-BondStudio-Share": TOKEN });
    expect(requestHeaders("POST", true, "", "#doc=abc")["X-BondStudio-Share"]).toBeUndefined();
    await request("POST", "/api/analyze", { model: {} });
    window.history.replaceState(null, "", "/"); // (taking a copy clears the address)
    await request("POST", "/api/analyze", { model: {} });
    expect(calls.map((c) => c.headers["X-BondStudio-Share"])).toEqual([TOKEN, undefined]);
  });
});

function Editor() {
  return (
    <div data-testid="editor">
      editor <AccountMenu />
    </div>
  );
}

describe("the sign-in gate on a share link", () => {
  it("shows the editor signed out, with Sign in; the sign-in page has Back", async () => {
    render(<SignInGate><Editor /></SignInGate>);
    await screen.findByTestId("editor");
    expect(screen.queryByTestId("sign-in")).toBeNull();
    expect(screen.queryByTestId("account-button")).toBeNull();
    fireEvent.click(screen.getByTestId("account-sign-in"));
    await screen.findByTestId("sign-in");
    expect(screen.queryByTestId("editor")).toBeNull();
    fireEvent.click(screen.getByTestId("sign-in-back"));
    await screen.findByTestId("editor");
  });

  it("shows the sign-in page, with no Back, when the address is no share link", async () => {
    window.history.replaceState(null, "", "/#doc=abc");
    render(<SignInGate><Editor /></SignInGate>);
    await screen.findByTestId("sign-in");
    expect(screen.queryByTestId("editor")).toBeNull();
    expect(screen.queryByTestId("sign-in-back")).toBeNull();
  });

  it("explains that a copy needs an account: Sign in shows the sign-in page", async () => {
    const store = new EditorStore();
    const onClose = vi.fn();
    render(
      <SignInGate>
        <SignInToCopy store={store} onClose={onClose} />
      </SignInGate>,
    );
    const dialog = await screen.findByTestId("copy-needs-sign-in");
    expect(dialog.textContent).toContain("sign in first");
    expect(screen.getByTestId("copy-download").textContent).toBe("Download");
    fireEvent.click(screen.getByTestId("copy-sign-in"));
    expect(onClose).toHaveBeenCalled();
    await screen.findByTestId("sign-in");
  });
});
