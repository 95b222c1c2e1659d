/**
 * Share by link. A saved model is shared by its server id (`#model=<id>`, optionally pinned to a
 * revision: `#model=<id>&rev=<n>`); a small unsaved one travels whole in the URL fragment
 * (`#doc=<deflate-raw, base64url>`), which never reaches the server. No dependency: the browser's
 * CompressionStream does the compressing.
 *
 * With accounts on, a saved model opens only for its owner (and its class), so it is shared by a
 * capability: `#shared=<token>`, a link the server made (read-only, revocable, maybe expiring)
 * that opens the model for whoever holds it, signed in or not.
 */

import { readDocument } from "./convert";
import type { ModelDocument } from "./document";

/** Longest fragment offered for a document carried in the link (browsers and chat tools cope). */
export const MAX_DOC_FRAGMENT = 16_000;

export type ShareTarget =
  | { kind: "model"; id: string; revision?: number }
  | { kind: "doc"; data: string }
  | { kind: "shared"; token: string };

/** The expiry choices of a share link, in days (null: never). */
export const EXPIRY_CHOICES: readonly (number | null)[] = [null, 1, 7, 30];

/** How an expiry choice reads in the dialog. */
export function expiryLabel(days: number | null): string {
  if (days === null) return "never expires";
  return days === 1 ? "expires in 1 day" : `expires in ${days} days`;
}

/** A share link token as the server makes them (URL-safe base64 of 32 bytes); anything else is no token. */
export const TOKEN_PATTERN = /^[A-Za-z0-9_-]{16,64}$/;

/** How a listed share link reads: open (until when), expired or revoked. */
export function shareLinkState(link: { state: string; expires_at?: string | null; revoked_at?: string | null }): string {
  if (link.state === "revoked") return `revoked ${shortTime(link.revoked_at)}`.trim();
  if (link.state === "expired") return `expired ${shortTime(link.expires_at)}`.trim();
  return link.expires_at ? `open until ${shortTime(link.expires_at)}` : "open, never expires";
}

function shortTime(at: string | null | undefined): string {
  return at ? at.slice(0, 16).replace("T", " ") : "";
}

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
  if (target.kind === "shared") return `#shared=${target.token}`;
  return `#model=${encodeURIComponent(target.id)}${target.revision ? `&rev=${target.revision}` : ""}`;
}

/** What a location's fragment asks to open, or null for an ordinary start. */
export function parseShareFragment(hash: string): ShareTarget | null {
  const params = new URLSearchParams(hash.replace(/^#/, ""));
  const doc = params.get("doc");
  if (doc) return { kind: "doc", data: doc };
  const token = params.get("shared");
  if (token !== null) return TOKEN_PATTERN.test(token) ? { kind: "shared", token } : null;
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
