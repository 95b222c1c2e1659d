/**
 * The REST client of the editor. Every call goes to the same origin (`/api/...`); errors come
 * back as `ApiError`, carrying the server's problems (each naming its field, elements and bonds).
 */

import type { ModelDocument } from "../core/document";
import type { InnerGraph } from "../core/innerView";
import type { ElementType } from "../core/library";
import { runNotesOf } from "../core/events";
import { parseShareFragment } from "../core/share";
import { stoppedAtOf } from "../core/stopping";
import type { Analysis, LibraryEntry, Problem, RevisionInfo, SavedModel, SavedModelInfo, SimulateAnswer, SimulateOptions, SimulationResult, ViewerState } from "./wire";

export class ApiError extends Error {
  constructor(
    readonly status: number,
    readonly problems: Problem[],
  ) {
    super(problems.map((p) => p.message + (p.hint ? ` (${p.hint})` : "")).join("; ") || `HTTP ${status}`);
  }
}

/** The readable cookie holding the session's CSRF token (set at sign-in; backend accounts/sessions.py). */
export const CSRF_COOKIE = "bondstudio_csrf";
/** The header every state-changing request echoes it in (403 `csrf` without it, with accounts on). */
export const CSRF_HEADER = "X-CSRF-Token";
const UNSAFE_METHODS = new Set(["POST", "PUT", "PATCH", "DELETE"]);

/** The CSRF token of this browser's session, from `document.cookie` (undefined: none, accounts off). */
export function csrfToken(cookies: string = typeof document === "undefined" ? "" : document.cookie): string | undefined {
  for (const part of cookies.split(";")) {
    const eq = part.indexOf("=");
    if (eq < 0) continue;
    if (part.slice(0, eq).trim() === CSRF_COOKIE) {
      const value = part.slice(eq + 1).trim();
      return value || undefined;
    }
  }
  return undefined;
}

/**
 * The header carrying the token of the share link this page was opened from (backend
 * api/share_pass.py): with accounts on it lets someone not signed in analyse and run the shared
 * model (the compute routes only; nothing is saved). A signed-in session needs none of it.
 */
export const SHARE_HEADER = "X-BondStudio-Share";
/** The live channel's subprotocol for the same (a browser's WebSocket cannot send headers). */
export const SHARE_PROTOCOL = "bondstudio.share";

/** The token of the share link in the page's address (`#shared=<token>`), if it has one. */
export function shareToken(hash: string = typeof window === "undefined" ? "" : window.location.hash): string | undefined {
  const target = parseShareFragment(hash);
  return target?.kind === "shared" ? target.token : undefined;
}

/**
 * The cookie carrying the same token to the 3D view (backend api/share_pass.py SHARE_COOKIE): its
 * page in the pane's iframe, that page's files and socket, the playback's event stream and the
 * export links send no header. Scoped to those paths and SameSite=Strict; the server reads it only
 * there, and only for a GET or a socket (what changes something still sends the header). Not in
 * a URL, so no access log holds the token.
 */
export const SHARE_COOKIE = "bondstudio_share";
/** The paths the 3D view's cookie is sent to. */
export const VIEWER_PASS_PATHS = ["/viser", "/api/viewer"] as const;

/** The `document.cookie` assignments giving the 3D view the share link's token, or (no token) taking it back. */
export function viewerPassCookies(token: string | undefined, secure: boolean): string[] {
  return VIEWER_PASS_PATHS.map((path) =>
    token
      ? `${SHARE_COOKIE}=${token}; Path=${path}; SameSite=Strict${secure ? "; Secure" : ""}`
      : `${SHARE_COOKIE}=; Path=${path}; Max-Age=0; SameSite=Strict${secure ? "; Secure" : ""}`,
  );
}

/** Give this page's 3D view the pass of the share link it was opened from (or none): before its iframe loads. */
export function passShareToViewer(): void {
  if (typeof document === "undefined") return;
  for (const cookie of viewerPassCookies(shareToken(), window.location.protocol === "https:")) document.cookie = cookie;
}

/** The live channel's subprotocols: with a share link's token, the pass; else none. */
export function shareProtocols(hash?: string): string[] {
  const token = shareToken(hash);
  return token ? [SHARE_PROTOCOL, `${SHARE_PROTOCOL}.${token}`] : [];
}

/**
 * The headers of one request: JSON when it has a body, the CSRF token when it changes something,
 * and the share link's token while the page is a share link's (taking a copy clears the address).
 */
export function requestHeaders(method: string, hasBody: boolean, cookies?: string, hash?: string): Record<string, string> {
  const headers: Record<string, string> = {};
  if (hasBody) headers["Content-Type"] = "application/json";
  if (UNSAFE_METHODS.has(method.toUpperCase())) {
    const token = csrfToken(cookies);
    if (token) headers[CSRF_HEADER] = token;
  }
  const share = shareToken(hash);
  if (share) headers[SHARE_HEADER] = share;
  return headers;
}

const signedOutListeners = new Set<() => void>();

/**
 * Call `listener` whenever the server answers 401 `not-signed-in` (the session ended: signed out
 * elsewhere, expired, revoked); the sign-in page (ui/SignIn.tsx) comes back. Returns the unsubscribe.
 */
export function onSignedOut(listener: () => void): () => void {
  signedOutListeners.add(listener);
  return () => signedOutListeners.delete(listener);
}

/**
 * One JSON request; a failure throws an ApiError carrying the server's problems. Every request of
 * the editor goes through here (same origin: the session cookie goes along), so each POST, PUT,
 * PATCH and DELETE carries the CSRF token.
 */
export async function request<T>(method: string, path: string, body?: unknown, signal?: AbortSignal): Promise<T> {
  const res = await fetch(path, {
    method,
    headers: requestHeaders(method, body !== undefined),
    body: body === undefined ? undefined : JSON.stringify(body),
    credentials: "same-origin",
    signal,
  });
  const text = await res.text();
  let data: unknown = undefined;
  try {
    data = text ? JSON.parse(text) : undefined;
  } catch {
    data = undefined;
  }
  if (!res.ok) {
    const problems = problemsOf(data, res.status, text);
    if (res.status === 401 && problems.some((p) => p.code === "not-signed-in")) for (const l of [...signedOutListeners]) l();
    throw new ApiError(res.status, problems);
  }
  return data as T;
}

/** The problems of an error body: `{detail: [...]}`, `{detail: "text"}` or anything else. */
export function problemsOf(data: unknown, status: number, text = ""): Problem[] {
  const detail = (data as { detail?: unknown } | undefined)?.detail;
  if (Array.isArray(detail)) {
    return detail.map((d) =>
      typeof d === "object" && d !== null
        ? { code: "error", severity: "error", ...(d as Partial<Problem>), message: String((d as Problem).message ?? (d as { msg?: string }).msg ?? d) } as Problem
        : { code: "error", severity: "error", message: String(d) },
    );
  }
  if (typeof detail === "string") return [{ code: "error", severity: "error", message: detail }];
  return [{ code: `http-${status}`, severity: "error", message: text.slice(0, 300) || `the server answered ${status}` }];
}

/**
 * A simulation's answer as the editor keeps it: its series, where a stopped run stopped, and the
 * events and warnings of its stats when it has any (core/events.ts).
 */
export function simulationResult(answer: SimulateAnswer): SimulationResult {
  const stoppedAt = stoppedAtOf(answer);
  const notes = runNotesOf(answer.stats);
  return {
    t: answer.t ?? [],
    series: answer.series ?? {},
    ...(stoppedAt === undefined ? {} : { stoppedAt }),
    ...(notes.eventCount > 0 || notes.warnings.length > 0 ? notes : {}),
  };
}

export const api = {
  showInViewer: (session: string, model: ModelDocument, result: SimulationResult) =>
    request<ViewerState>("POST", `/api/viewer/${encodeURIComponent(session)}/result`, { model, result: { t: result.t, series: result.series } }),
  viewerTime: (session: string, time: number) =>
    request<ViewerState>("POST", `/api/viewer/${encodeURIComponent(session)}/time`, { time, playing: false }),
  viewerPlayback: (session: string, playing: boolean, speed?: number) =>
    request<ViewerState>("POST", `/api/viewer/${encodeURIComponent(session)}/playback`, { playing, speed }),
  elements: () => request<ElementType[]>("GET", "/api/elements"),
  library: () => request<LibraryEntry[]>("GET", "/api/library"),
  libraryModel: (name: string) => request<ModelDocument>("GET", `/api/library/${encodeURIComponent(name)}`),
  analyze: (model: ModelDocument, signal?: AbortSignal) => request<Analysis>("POST", "/api/analyze", { model }, signal),
  /** A run; with `run` (core/stopping.ts newRunId) it can be stopped while in flight (`stopRun`). */
  simulate: (model: ModelDocument, options: SimulateOptions = {}, signal?: AbortSignal, run?: string) =>
    request<SimulateAnswer>("POST", "/api/simulate", { model, ...options, ...(run ? { run } : {}) }, signal).then(simulationResult),
  /** Stop the run of this id (`POST /api/runs/{run}/stop`): 404 (an ApiError) when it is no longer in flight. */
  stopRun: (run: string) => request<{ run: string; status: string }>("POST", `/api/runs/${encodeURIComponent(run)}/stop`),
  /** The inner graph of a module element (`path`: instances nested inside it, outermost first). */
  moduleInner: (model: ModelDocument, element: string, path: string[] = [], signal?: AbortSignal) =>
    request<InnerGraph>("POST", "/api/modules/inner", { model, element, path }, signal),
  /** The saved models (the first page, latest change first); `sketches`: each with a small picture of its graph. */
  models: (options: { sketches?: boolean; deleted?: boolean } = {}) => {
    const query = new URLSearchParams();
    if (options.sketches) query.set("sketches", "true");
    if (options.deleted) query.set("deleted", "true");
    const q = query.toString();
    return request<SavedModelInfo[]>("GET", `/api/models${q ? `?${q}` : ""}`);
  },
  /** Give a saved model a new name (no new revision). */
  renameModel: (id: string, name: string) => request<SavedModelInfo>("PATCH", `/api/models/${encodeURIComponent(id)}`, { name }),
  /** Move a saved model to the trash (restorable). */
  deleteModel: (id: string) => request<SavedModelInfo>("DELETE", `/api/models/${encodeURIComponent(id)}`),
  /** Take a saved model out of the trash. */
  restoreModel: (id: string) => request<SavedModelInfo>("POST", `/api/models/${encodeURIComponent(id)}/restore`),
  openModel: (id: string) => request<SavedModel>("GET", `/api/models/${encodeURIComponent(id)}`),
  createModel: (model: ModelDocument, name?: string, message = "") =>
    request<SavedModel>("POST", "/api/models", { model, name, message }),
  saveModel: (id: string, model: ModelDocument, baseRevision?: number, message = "") =>
    request<SavedModel>("PUT", `/api/models/${encodeURIComponent(id)}`, {
      model,
      name: model.name, // the saved model takes the document's (possibly new) name
      message,
      base_revision: baseRevision,
    }),
  revisions: (id: string) => request<RevisionInfo[]>("GET", `/api/models/${encodeURIComponent(id)}/revisions`),
  openRevision: (id: string, n: number) =>
    request<SavedModel>("GET", `/api/models/${encodeURIComponent(id)}/revisions/${n}`),
};
