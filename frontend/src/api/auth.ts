/**
 * Signing in (`/api/auth`; backend/bondstudio/api/routers/auth.py): who is signed in, sign in
 * and out, and one's own sessions. With accounts off `me()` says `auth: false` and nothing else
 * here is needed. Every call goes through client.ts's `request` (the CSRF token on changes).
 */

import { request } from "./client";
import type { components } from "./schema.gen";

type S = components["schemas"];

/** Who is signed in on this browser: `auth` false (accounts off), a user, or nobody (`user` null). */
export type Me = S["Me"];
export type SignedInUser = S["UserOut"];
/** One of my sessions (a browser signed in); `current` is this one. */
export type SessionInfo = S["SessionOut"];

const enc = encodeURIComponent;

export const authApi = {
  me: () => request<Me>("GET", "/api/auth/me"),
  login: (email: string, password: string) => request<Me>("POST", "/api/auth/login", { email, password }),
  logout: () => request<void>("POST", "/api/auth/logout"),
  sessions: () => request<SessionInfo[]>("GET", "/api/auth/sessions"),
  revokeSession: (id: string) => request<void>("DELETE", `/api/auth/sessions/${enc(id)}`),
};

/** The seconds a 429's problem asks to wait ("wait 12 s and try again"), if it says. */
export function retryAfterSeconds(hint: string | null | undefined): number | undefined {
  const m = /wait (\d+) s/.exec(hint ?? "");
  return m ? Number(m[1]) : undefined;
}
