import { describe, expect, it } from "vitest";
import { DRAFT_KEY, readDraft, writeDraft, type KeyValue } from "./persist";
import { emptyDocument } from "./document";
import { serializeDocument } from "./convert";

function memory(): KeyValue & { data: Map<string, string> } {
  const data = new Map<string, string>();
  return {
    data,
    getItem: (k) => data.get(k) ?? null,
    setItem: (k, v) => void data.set(k, v),
    removeItem: (k) => void data.delete(k),
  };
}

describe("drafts", () => {
  it("round-trip the document, its baseline and where it was saved", () => {
    const s = memory();
    const doc = { ...emptyDocument("Mine"), elements: [{ id: "C1", type: "C" }], layout: { elements: { C1: { x: 20, y: 40 } } } };
    writeDraft(s, { doc, baseline: serializeDocument(emptyDocument("Mine")), saved: { id: "abc", revision: 3 } });
    const d = readDraft(s)!;
    expect(d.doc).toEqual(doc);
    expect(d.saved).toEqual({ id: "abc", revision: 3 });
    expect(d.baseline).not.toBe(serializeDocument(d.doc));
  });

  it("drop a draft that cannot be read", () => {
    const s = memory();
    s.setItem(DRAFT_KEY, "{broken");
    expect(readDraft(s)).toBeNull();
    expect(s.data.has(DRAFT_KEY)).toBe(false);
    expect(readDraft(memory())).toBeNull();
  });
});
