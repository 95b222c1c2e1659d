/**
 * Share by link. A saved model is shared by its server id (`#model=<id>`, optionally pinned to a
 * revision: `#model=<id>&rev=<n>`); a small unsaved one travels whole in the URL fragment
 * (`#doc=<deflate-raw, base64url>`), which never reaches the server. No dependency: the browser's
 * CompressionStream does the compressing.
 */

import { readDocument } from "./convert";
import type { ModelDocument } from "./document";

/** Longest fragment offered for a document carried in the link (browsers and chat tools cope). */
export const MAX_DOC_FRAGMENT = 16_000;

export type ShareTarget = { kind: "model"; id: string; revision?: number } | { kind: "doc"; data: string };

async function through(bytes: Uint8Array, stream: CompressionStream | DecompressionStream): Promise<Uint8Array> {
  const out = new Blob([bytes as BlobPart]).stream().pipeThrough(stream);
  return new Uint8Array(await new Response(out).arrayBuffer());
}

export function toBase64Url(bytes: Uint8Array): string {
  let bin = "";
  for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(bin).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "");
}

export function fromBase64Url(text: string): Uint8Array {
  const b64 = text.replace(/-/g, "+").replace(/_/g, "/");
  const bin = atob(b64 + "=".repeat((4 - (b64.length % 4)) % 4));
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

/** The document, compact JSON, deflated, base64url: what goes after `#doc=`. */
export async function encodeDocument(doc: ModelDocument): Promise<string> {
  const bytes = new TextEncoder().encode(JSON.stringify(doc));
  return toBase64Url(await through(bytes, new CompressionStream("deflate-raw")));
}

/** The document a `#doc=` fragment carries; throws (a DocumentError or a decoding error) when it is damaged. */
export async function decodeDocument(data: string): Promise<ModelDocument> {
  let text: string;
  try {
    text = new TextDecoder().decode(await through(fromBase64Url(data), new DecompressionStream("deflate-raw")));
  } catch {
    throw new Error("the link is damaged: its model cannot be unpacked (was it cut short?)");
  }
  return readDocument(JSON.parse(text));
}

/** The fragment of a share link. */
export function shareFragment(target: ShareTarget): string {
  if (target.kind === "doc") return `#doc=${target.data}`;
  return `#model=${encodeURIComponent(target.id)}${target.revision ? `&rev=${target.revision}` : ""}`;
}

/** What a location's fragment asks to open, or null for an ordinary start. */
export function parseShareFragment(hash: string): ShareTarget | null {
  const params = new URLSearchParams(hash.replace(/^#/, ""));
  const doc = params.get("doc");
  if (doc) return { kind: "doc", data: doc };
  const id = params.get("model");
  if (id) {
    const rev = Number(params.get("rev"));
    return Number.isInteger(rev) && rev > 0 ? { kind: "model", id, revision: rev } : { kind: "model", id };
  }
  return null;
}

/**
 * How to share the document: by its server id when it is saved and unchanged, else whole in the
 * link when that is short enough, else not at all (save it first).
 */
export async function shareTargetFor(
  doc: ModelDocument,
  saved: { id: string; revision?: number; opened?: number } | null,
  dirty: boolean,
): Promise<ShareTarget | { kind: "too-large"; length: number }> {
  // The revision on screen: an older one opened from Revisions is shared as that one.
  if (saved && !dirty) return { kind: "model", id: saved.id, revision: saved.opened ?? saved.revision };
  const data = await encodeDocument(doc);
  return data.length <= MAX_DOC_FRAGMENT ? { kind: "doc", data } : { kind: "too-large", length: data.length };
}
