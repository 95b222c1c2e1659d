/**
 * The Open dialog's list: your saved models first (latest change first, as the server lists
 * them), then the model library, both narrowed by the search field as it is typed.
 *
 * A search is words: a model is listed when every word is in its name or description (a library
 * model's title, file name and description; a saved model's name), ignoring case and accents.
 * The words are looked for as plain text (no pattern), so `(`, `*` or `__proto__` are just
 * characters to find.
 */

import type { LibraryEntry, SavedModelInfo } from "../api/wire";

/** One row of the dialog: a saved model or a library model. */
export type OpenEntry = { kind: "saved"; key: string; model: SavedModelInfo } | { kind: "library"; key: string; model: LibraryEntry };

/** Text as the search compares it: lower case, accents dropped (é finds e, and e finds é). */
export function foldText(text: string): string {
  return text.normalize("NFKD").replace(/\p{M}/gu, "").toLowerCase();
}

/** The words of a search, folded; none for a blank search (which lists everything). */
export function searchWords(query: string): string[] {
  return foldText(query).split(/\s+/).filter(Boolean);
}

/** Whether every word is found in one of the texts. */
export function matchesWords(texts: string[], words: string[]): boolean {
  if (words.length === 0) return true;
  const folded = texts.map(foldText);
  return words.every((w) => folded.some((t) => t.includes(w)));
}

/** The dialog's rows for a search: the saved models that match, then the library models that match. */
export function openEntries(saved: readonly SavedModelInfo[] | null, library: readonly LibraryEntry[] | null, query: string): OpenEntry[] {
  const words = searchWords(query);
  const mine: OpenEntry[] = (saved ?? []).filter((m) => matchesWords([m.name], words)).map((m) => ({ kind: "saved", key: `saved-${m.id}`, model: m }));
  const shipped: OpenEntry[] = (library ?? [])
    .filter((m) => matchesWords([m.title, m.name, m.description], words))
    .map((m) => ({ kind: "library", key: `library-${m.name}`, model: m }));
  return [...mine, ...shipped];
}
