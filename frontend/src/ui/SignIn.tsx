/**
 * Accounts in the editor (api/auth.ts). `SignInGate` asks the server who is signed in: with
 * accounts off (`auth: false`) it shows the editor as always and nothing of this appears; with
 * accounts on and nobody signed in it shows the sign-in page instead of the editor, and again
 * whenever the server answers 401 `not-signed-in` (the session ended). `AccountMenu`, on the
 * toolbar, shows who is signed in, their sessions (each revocable) and Sign out.
 *
 * Every name, e-mail and user agent is shown as React text, never as HTML.
 */

import { createContext, useCallback, useContext, useEffect, useMemo, useRef, useState, type FormEvent, type ReactNode } from "react";
import { authApi, retryAfterSeconds, type Me, type SessionInfo } from "../api/auth";
import { ApiError, onSignedOut, shareToken } from "../api/client";
import { browserName, sessionTimes } from "../core/sessions";
import { JoinClassForm } from "./Classes";
import { Dialog } from "./Dialog";
import "./signIn.css";

interface Account {
  me: Me;
  signOut: () => Promise<void>;
  /** Show the sign-in page (someone looking at a share link signed out). */
  signIn: () => void;
}

const AccountContext = createContext<Account | null>(null);

/** The account of this browser (null outside a `SignInGate`, or before it knows). */
export function useAccount(): Account | null {
  return useContext(AccountContext);
}

/** What a failed sign-in says: the server's message, a 429's wait, or a network failure. */
export function signInError(error: unknown): string {
  if (error instanceof ApiError) {
    if (error.status === 429) {
      const wait = retryAfterSeconds(error.problems[0]?.hint);
      return `Too many sign-in attempts. Try again in ${wait ?? 60} s.`;
    }
    if (error.status === 401) return "The e-mail or the password is wrong.";
    return error.problems.map((p) => p.message).join("; ") || `The server answered ${error.status}.`;
  }
  return "The server cannot be reached. Check the connection and try again.";
}

export function SignInPage({ onSignedIn, onBack }: { onSignedIn: (me: Me) => void; onBack?: () => void }) {
  const [email, setEmail] = useState("");
  const [password, setPassword] = useState("");
  const [error, setError] = useState<string | null>(null);
  const [busy, setBusy] = useState(false);
  const [joining, setJoining] = useState(false);
  const [joinError, setJoinError] = useState<string | null>(null);
  const joined = async () => {
    // Joining with a code made the student's account and signed it in: ask who that is.
    setJoinError(null);
    try {
      onSignedIn(await authApi.me());
    } catch (err) {
      setJoinError(signInError(err));
    }
  };
  const submit = async (e: FormEvent) => {
    e.preventDefault();
    setBusy(true);
    setError(null);
    try {
      onSignedIn(await authApi.login(email, password));
    } catch (err) {
      setError(signInError(err));
      setPassword("");
    } finally {
      setBusy(false);
    }
  };
  return (
    <div className="bs-signin-page">
      <form className="bs-signin" data-testid="sign-in" onSubmit={(e) => void submit(e)} aria-label="Sign in">
        <h1>BondStudio</h1>
        <p>Sign in with the account your teacher or the server's admin gave you.</p>
        <label htmlFor="bs-signin-email">E-mail</label>
        <input
          id="bs-signin-email"
          data-testid="sign-in-email"
          type="email"
          autoComplete="username"
          required
          maxLength={254}
          value={email}
          onChange={(e) => setEmail(e.target.value)}
          autoFocus
        />
        <label htmlFor="bs-signin-password">Password</label>
        <input
          id="bs-signin-password"
          data-testid="sign-in-password"
          type="password"
          autoComplete="current-password"
          required
          maxLength={1024}
          value={password}
          onChange={(e) => setPassword(e.target.value)}
        />
        <button type="submit" className="bs-primary" data-testid="sign-in-submit" disabled={busy}>
          {busy ? "Signing in…" : "Sign in"}
        </button>
        {error && (
          <div className="bs-signin-error" role="alert" data-testid="sign-in-error">
            {error}
          </div>
        )}
        {!joining && (
          <button type="button" className="bs-link" data-testid="sign-in-join" onClick={() => setJoining(true)}>
            New student? Join a class with its code
          </button>
        )}
        {onBack && (
          <button type="button" className="bs-link" data-testid="sign-in-back" onClick={onBack}>
            Back to the shared model
          </button>
        )}
      </form>
      {joining && (
        <div className="bs-signin bs-signin-join">
          <JoinClassForm signedOut onJoined={() => void joined()} onError={setJoinError} />
          {joinError && (
            <div className="bs-signin-error" role="alert" data-testid="join-error">
              {joinError}
            </div>
          )}
        </div>
      )}
    </div>
  );
}

/**
 * The editor, behind the sign-in page when the server has accounts on; but a page opened from a
 * share link (`#shared=`) shows its model read-only to someone not signed in too (the link's
 * token lets them analyse and run it: api/client.ts), with Sign in on the toolbar.
 */
export function SignInGate({ children }: { children: ReactNode }) {
  const [me, setMe] = useState<Me | undefined>(undefined);
  const [signingIn, setSigningIn] = useState(false);
  useEffect(() => {
    let live = true;
    authApi.me().then(
      (m) => live && setMe(m),
      // An older server without /api/auth/me, or none at all: the editor as before.
      () => live && setMe({ auth: false, user: null, csrf: null }),
    );
    const off = onSignedOut(() => setMe((m) => (m?.auth ? { auth: true, user: null, csrf: null } : m)));
    return () => {
      live = false;
      off();
    };
  }, []);
  const signOut = useCallback(async () => {
    try {
      await authApi.logout();
    } finally {
      setMe({ auth: true, user: null, csrf: null });
    }
  }, []);
  const signIn = useCallback(() => setSigningIn(true), []);
  const signedIn = useCallback((m: Me) => {
    setSigningIn(false);
    setMe(m);
  }, []);
  const account = useMemo(() => (me ? { me, signOut, signIn } : null), [me, signOut, signIn]);
  if (me === undefined) return null; // (one request; the editor appears when it answers)
  if (me.auth && !me.user) {
    const holdsLink = shareToken() !== undefined;
    if (signingIn || !holdsLink) return <SignInPage onSignedIn={signedIn} onBack={holdsLink ? () => setSigningIn(false) : undefined} />;
  }
  return <AccountContext.Provider value={account}>{children}</AccountContext.Provider>;
}

function SessionsDialog({ onClose }: { onClose: () => void }) {
  const [sessions, setSessions] = useState<SessionInfo[] | null>(null);
  const [error, setError] = useState<string | null>(null);
  const load = useCallback(() => {
    authApi.sessions().then(setSessions, (e: unknown) => setError(e instanceof Error ? e.message : String(e)));
  }, []);
  useEffect(load, [load]);
  const revoke = async (id: string) => {
    try {
      await authApi.revokeSession(id);
      load();
    } catch (e) {
      setError(e instanceof Error ? e.message : String(e));
    }
  };
  return (
    <Dialog label="Sessions" title="Sessions" testId="sessions-dialog" onClose={onClose}>
      <p className="bs-muted">Each browser signed in to your account. Revoke one you do not recognise, or one left signed in elsewhere.</p>
      {error && <p className="bs-error">{error}</p>}
      {sessions === null && !error && <p className="bs-muted">Loading…</p>}
      <ul className="bs-sessions">
        {sessions?.map((s) => (
          <li key={s.id} data-testid="session-row" data-current={s.current ? "true" : "false"}>
            <span title={s.user_agent}>
              <strong>{browserName(s.user_agent)}</strong>
              {s.current && <span className="bs-session-current">This browser</span>}
              <br />
              <span className="bs-muted">
                {s.address} · {sessionTimes(s.created_at, s.last_seen_at)}
              </span>
            </span>
            {!s.current && (
              <button type="button" data-testid="session-revoke" onClick={() => void revoke(s.id)}>
                Revoke
              </button>
            )}
          </li>
        ))}
      </ul>
    </Dialog>
  );
}

/** Who is signed in, on the toolbar: name and role, Sessions, Sign out. Nothing with accounts off. */
export function AccountMenu() {
  const account = useAccount();
  const [open, setOpen] = useState(false);
  const [sessions, setSessions] = useState(false);
  const host = useRef<HTMLSpanElement>(null);
  const close = useCallback(() => setOpen(false), []);
  useEffect(() => {
    if (!open) return;
    const away = (e: PointerEvent) => {
      if (!host.current?.contains(e.target as Node)) close();
    };
    document.addEventListener("pointerdown", away, true);
    return () => document.removeEventListener("pointerdown", away, true);
  }, [open, close]);
  const user = account?.me.auth ? account.me.user : null;
  if (account?.me.auth && !user) {
    // Looking at a share link signed out: signing in lets one take a copy of one's own.
    return (
      <button type="button" className="bs-account-button" data-testid="account-sign-in" onClick={account.signIn}>
        Sign in
      </button>
    );
  }
  if (!account || !user) return null;
  return (
    <span className="bs-account" ref={host}>
      <button type="button" className="bs-account-button" data-testid="account-button" aria-haspopup="menu" aria-expanded={open} title={user.email} onClick={() => setOpen((o) => !o)}>
        {user.name || user.email}
      </button>
      {open && (
        <div className="bs-account-menu" role="menu" data-testid="account-menu">
          <span className="bs-account-who">
            <strong data-testid="account-name">{user.name}</strong>
            <span className="bs-muted">{user.email}</span>
            <br />
            <span data-testid="account-role">{user.role}</span>
          </span>
          <button
            type="button"
            role="menuitem"
            data-testid="account-sessions"
            onClick={() => {
              setOpen(false);
              setSessions(true);
            }}
          >
            Sessions
          </button>
          <button type="button" role="menuitem" data-testid="sign-out" onClick={() => void account.signOut()}>
            Sign out
          </button>
        </div>
      )}
      {sessions && <SessionsDialog onClose={() => setSessions(false)} />}
    </span>
  );
}
