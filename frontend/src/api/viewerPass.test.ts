// @vitest-environment jsdom
import { afterEach, describe, expect, it, vi } from "vitest";
import { SHARE_COOKIE, passShareToViewer, viewerPassCookies } from "./client";

/**
 * The 3D view's pass (backend api/share_pass.py): its page in an iframe, that page's socket and
 * the event stream send no header, so a share link's token goes to them in a cookie scoped to
 * their paths; a page that holds no link takes the cookie back.
 */

const TOKEN = "Ab3_-".padEnd(43, "x");

describe("the 3D view's share cookie", () => {
  afterEach(() => {
    vi.restoreAllMocks();
    window.location.hash = "";
  });

  it("is scoped to the 3D view's paths, same-site only, Secure on https", () => {
    expect(viewerPassCookies(TOKEN, false)).toEqual([
      `${SHARE_COOKIE}=${TOKEN}; Path=/viser; SameSite=Strict`,
      `${SHARE_COOKIE}=${TOKEN}; Path=/api/viewer; SameSite=Strict`,
    ]);
    for (const cookie of viewerPassCookies(TOKEN, true)) expect(cookie.endsWith("; Secure")).toBe(true);
  });

  it("is expired on both paths without a link", () => {
    const cookies = viewerPassCookies(undefined, false);
    expect(cookies).toHaveLength(2);
    for (const cookie of cookies) expect(cookie).toMatch(new RegExp(`^${SHARE_COOKIE}=; Path=/(viser|api/viewer); Max-Age=0;`));
  });

  it("carries the token of the page's #shared= link, and nothing of any other address", () => {
    const set = vi.spyOn(document, "cookie", "set");
    window.location.hash = `#shared=${TOKEN}`;
    passShareToViewer();
    expect(set.mock.calls.map((c) => c[0])).toEqual(viewerPassCookies(TOKEN, false));
    set.mockClear();
    window.location.hash = "#shared=not;a=token"; // (not a token: nothing of it goes into a cookie)
    passShareToViewer();
    expect(set.mock.calls.map((c) => c[0])).toEqual(viewerPassCookies(undefined, false));
  });
});
