import { describe, expect, it } from "vitest";
import { readFileSync } from "node:fs";
import { readDocument } from "./convert";
import { emptyDocument } from "./document";
import {
  decodeDocument,
  encodeDocument,
  EXPIRY_CHOICES,
  expiryLabel,
  fromBase64Url,
  MAX_DOC_FRAGMENT,
  parseShareFragment,
  shareFragment,
  shareLinkState,
  shareTargetFor,
  toBase64Url,
} from "./share";

const stringTube = readDocument(JSON.parse(readFileSync(new URL("../../../models/string_tube_unlike.json", import.meta.url), "utf8")));

describe("share links", () => {
  it("base64url round-trips any bytes, without padding or URL-unsafe characters", () => {
    const bytes = new Uint8Array(300).map((_, i) => (i * 37) % 256);
    const text = toBase64Url(bytes);
    expect(text).toMatch(/^[A-Za-z0-9_-]+$/);
    expect(fromBase64Url(text)).toEqual(bytes);
    expect(fromBase64Url(toBase64Url(new Uint8Array([251])))).toEqual(new Uint8Array([251]));
  });

  it("a document survives the fragment round trip, parameters and plots included", async () => {
    const data = await encodeDocument(stringTube);
    expect(data.length).toBeLessThan(MAX_DOC_FRAGMENT);
    expect(data.length).toBeLessThan(JSON.stringify(stringTube).length / 2);
    const target = parseShareFragment(shareFragment({ kind: "doc", data }));
    expect(target).toEqual({ kind: "doc", data });
    const back = await decodeDocument((target as { data: string }).data);
    expect(back).toEqual(stringTube);
  });

  it("a damaged fragment is refused with a reason", async () => {
    const data = await encodeDocument(emptyDocument("x"));
    await expect(decodeDocument(data.slice(0, data.length - 6))).rejects.toThrow(/damaged|JSON|model/);
  });

  it("reads model ids and revisions from the fragment", () => {
    expect(parseShareFragment("#model=abc123")).toEqual({ kind: "model", id: "abc123" });
    expect(parseShareFragment("#model=abc&rev=3")).toEqual({ kind: "model", id: "abc", revision: 3 });
    expect(shareFragment({ kind: "model", id: "abc", revision: 3 })).toBe("#model=abc&rev=3");
    expect(parseShareFragment("")).toBeNull();
    expect(parseShareFragment("#something")).toBeNull();
  });

  it("shares a saved unchanged model by id, else the document itself", async () => {
    expect(await shareTargetFor(stringTube, { id: "m1", revision: 2 }, false)).toEqual({ kind: "model", id: "m1", revision: 2 });
    // Revision 1 opened from Revisions while the latest is 2: the link opens what is on screen.
    expect(await shareTargetFor(stringTube, { id: "m1", revision: 2, opened: 1 }, false)).toEqual({ kind: "model", id: "m1", revision: 1 });
    expect((await shareTargetFor(stringTube, { id: "m1" }, true)).kind).toBe("doc");
    expect((await shareTargetFor(stringTube, null, false)).kind).toBe("doc");
  });

  it("reads a capability link's token, and nothing that is no token", () => {
    const token = "Abc_-0123456789abcdefghijklmnopqrstuvwxyzAB";
    expect(parseShareFragment(shareFragment({ kind: "shared", token }))).toEqual({ kind: "shared", token });
    expect(shareFragment({ kind: "shared", token })).toBe(`#shared=${token}`);
    expect(parseShareFragment("#shared=")).toBeNull();
    expect(parseShareFragment("#shared=short")).toBeNull();
    expect(parseShareFragment("#shared=%3Cscript%3Ealert(1)%3C%2Fscript%3Exxxxxxxxxxxxxxxx")).toBeNull();
    expect(parseShareFragment(`#shared=${"x".repeat(65)}`)).toBeNull();
    // A document in the link still opens as before.
    expect(parseShareFragment("#doc=abc")).toEqual({ kind: "doc", data: "abc" });
  });

  it("offers never, 1, 7 and 30 days, and says how a listed link stands", () => {
    expect(EXPIRY_CHOICES).toEqual([null, 1, 7, 30]);
    expect(EXPIRY_CHOICES.map(expiryLabel)).toEqual(["never expires", "expires in 1 day", "expires in 7 days", "expires in 30 days"]);
    expect(shareLinkState({ state: "open", expires_at: null })).toBe("open, never expires");
    expect(shareLinkState({ state: "open", expires_at: "2030-01-08T12:00:00.000000Z" })).toBe("open until 2030-01-08 12:00");
    expect(shareLinkState({ state: "expired", expires_at: "2030-01-08T12:00:00.000000Z" })).toBe("expired 2030-01-08 12:00");
    expect(shareLinkState({ state: "revoked", revoked_at: "2030-01-02T03:04:05.000000Z" })).toBe("revoked 2030-01-02 03:04");
  });
});
