import { describe, expect, it } from "vitest";
import { viewerSession } from "./View3D";

function memory() {
  const data = new Map<string, string>();
  return { getItem: (k: string) => data.get(k) ?? null, setItem: (k: string, v: string) => void data.set(k, v) };
}

describe("viewerSession", () => {
  it("makes one valid session id per tab and keeps it", () => {
    const s = memory();
    const id = viewerSession(s);
    expect(id).toMatch(/^[A-Za-z0-9_-]{1,64}$/);
    expect(viewerSession(s)).toBe(id);
    expect(viewerSession(memory())).not.toBe(id);
  });
  it("replaces a stored id the server would refuse", () => {
    const s = memory();
    s.setItem("bondstudio:viewer-session", "bad id!");
    expect(viewerSession(s)).toMatch(/^tab-/);
  });
});
