/**
 * Unsaved work survives a reload: the document (with where it was saved and what counts as
 * unchanged) is kept in the browser's storage after every edit, and read back on start.
 */

import { readDocument, serializeDocument } from "./convert";
import type { ModelDocument } from "./document";
import type { SavedRef } from "./store";

export const DRAFT_KEY = "bondstudio:draft:v1";

export interface Draft {
  doc: ModelDocument;
  baseline: string;
  saved: SavedRef | null;
}

/** The part of Storage that drafts use (so tests can pass a Map-backed fake). */
export interface KeyValue {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
  removeItem(key: string): void;
}

export function writeDraft(storage: KeyValue, draft: Draft): void {
  storage.setItem(DRAFT_KEY, JSON.stringify({ doc: draft.doc, baseline: draft.baseline, saved: draft.saved }));
}

/** The kept draft, or null when there is none or it cannot be read (it is then dropped). */
export function readDraft(storage: KeyValue): Draft | null {
  const text = storage.getItem(DRAFT_KEY);
  if (!text) return null;
  try {
    const raw = JSON.parse(text) as { doc: unknown; baseline?: unknown; saved?: SavedRef | null };
    const doc = readDocument(raw.doc);
    return {
      doc,
      baseline: typeof raw.baseline === "string" ? raw.baseline : serializeDocument(doc),
      saved: raw.saved ?? null,
    };
  } catch {
    storage.removeItem(DRAFT_KEY);
    return null;
  }
}
