import { describe, expect, it } from "vitest";
import { SESSION_ID, newViewerSession, viewerSession, viewerUrl } from "./View3D";

function memory() {
  const data = new Map<string, string>();
  return { getItem: (k: string) => data.get(k) ?? null, setItem: (k: string, v: string) => void data.set(k, v) };
}

describe("viewerSession", () => {
  it("makes one unguessable session id per tab and keeps it", () => {
    const s = memory();
    const id = viewerSession(s);
    expect(id).toMatch(/^tab-[0-9a-f]{32}$/);
    expect(id).toMatch(/^[A-Za-z0-9_-]{1,64}$/); // as the server's path parameter
    expect(viewerSession(s)).toBe(id);
    expect(viewerSession(memory())).not.toBe(id);
  });
  it("replaces a stored id the server would refuse, or an old guessable one", () => {
    for (const old of ["bad id!", "tab-k3j4h5g6f7", "preview-1-string_tube_unlike", "a"]) {
      const s = memory();
      s.setItem("bondstudio:viewer-session", old);
      const id = viewerSession(s);
      expect(id).not.toBe(old);
      expect(id).toMatch(SESSION_ID);
      expect(s.getItem("bondstudio:viewer-session")).toBe(id);
    }
  });
  it("takes its 128 bits from crypto.getRandomValues", () => {
    let asked = 0;
    const fixed = {
      getRandomValues<T extends ArrayBufferView | null>(a: T): T {
        asked++;
        (a as unknown as Uint8Array).set(Array.from({ length: 16 }, (_, i) => i * 17));
        return a;
      },
    };
    expect(newViewerSession(fixed)).toBe("tab-00112233445566778899aabbccddeeff");
    expect(asked).toBe(1);
    const many = new Set(Array.from({ length: 1000 }, () => newViewerSession()));
    expect(many.size).toBe(1000);
  });
});

describe("viewerUrl", () => {
  it("names the session in the viewer page's URL, and folds viser's panel when asked", () => {
    expect(viewerUrl("tab-00ff")).toBe("/viser/?session=tab-00ff");
    expect(viewerUrl("tab-00ff", "minimized")).toBe("/viser/?session=tab-00ff&panel=minimized");
    expect(viewerUrl("tab-00ff", "open")).toBe("/viser/?session=tab-00ff");
  });
  it("encodes an id so it cannot add parameters of its own", () => {
    const url = new URL(viewerUrl("a&panel=open#x y"), "http://host");
    expect(url.searchParams.get("session")).toBe("a&panel=open#x y");
    expect(url.searchParams.getAll("panel")).toEqual([]);
    expect(url.hash).toBe("");
  });
});
