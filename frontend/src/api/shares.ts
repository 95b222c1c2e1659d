/**
 * Share links (`/api/models/{id}/shares`, `/api/shared/{token}`; backend/bondstudio/api/routers/shares.py):
 * the owner of a saved model makes read-only links (optionally expiring), lists and revokes them;
 * whoever holds a link opens the model, signed in or not. Every call goes through client.ts's
 * `request` (the CSRF token on changes).
 */

import { request } from "./client";
import type { components } from "./schema.gen";
import type { SavedModel } from "./wire";

type S = components["schemas"];

/** A share link as listed (never its token). */
export type ShareInfo = S["ShareInfo"];
/** A share link just made: with its token and the editor's link, shown this once. */
export type ShareOut = S["ShareOut"];

const enc = encodeURIComponent;

export const sharesApi = {
  create: (modelId: string, options: { revision?: number; expiresInDays?: number | null } = {}) =>
    request<ShareOut>("POST", `/api/models/${enc(modelId)}/shares`, {
      ...(options.revision ? { revision: options.revision } : {}),
      ...(options.expiresInDays ? { expires_in_days: options.expiresInDays } : {}),
    }),
  list: (modelId: string) => request<ShareInfo[]>("GET", `/api/models/${enc(modelId)}/shares`),
  revoke: (modelId: string, shareId: string) => request<ShareInfo>("DELETE", `/api/models/${enc(modelId)}/shares/${enc(shareId)}`),
  /** The model a link opens, read-only. */
  open: (token: string) => request<SavedModel>("GET", `/api/shared/${enc(token)}`),
  /** Whether this server has accounts (then a saved model is shared by a link the server makes). */
  accountsOn: () => request<{ auth: boolean }>("GET", "/api/auth/me").then((me) => !!me.auth, () => false),
};
