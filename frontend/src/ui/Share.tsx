import { memo, useCallback, useEffect, useState } from "react";
import { api, ApiError } from "../api/client";
import { sharesApi, type ShareInfo, type ShareOut } from "../api/shares";
import type { EngineSync } from "../api/sync";
import { readDocument } from "../core/convert";
import {
  decodeDocument,
  EXPIRY_CHOICES,
  expiryLabel,
  parseShareFragment,
  shareFragment,
  shareLinkState,
  shareTargetFor,
  type ShareTarget,
} from "../core/share";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";
import { useFollowing } from "./Follow";
import "./classroom.css";
import { Dialog } from "./Dialog";
import { useAccount } from "./SignIn";
import { SignInToCopy } from "./SignInToCopy";

/** Whether the page was opened from a share link (then no kept draft is restored over it). */
export function openedFromShareLink(): boolean {
  return typeof window !== "undefined" && parseShareFragment(window.location.hash) !== null;
}

async function openTarget(store: EditorStore, sync: EngineSync, target: ShareTarget): Promise<boolean> {
  try {
    let doc;
    if (target.kind === "doc") doc = await decodeDocument(target.data);
    else if (target.kind === "shared") doc = readDocument((await sharesApi.open(target.token)).document);
    else {
      const m = target.revision ? await api.openRevision(target.id, target.revision) : await api.openModel(target.id);
      doc = readDocument(m.document);
    }
    store.load(doc, { readOnly: true });
    // Ready to run: the first analysis without errors simulates by itself.
    sync.runWhenAnalysed();
    store.notify(`Opened the shared model ${doc.name} (read-only)`);
    return true;
  } catch (e) {
    store.notify(`could not open the shared link: ${(e as Error).message}`, "error");
    return false;
  }
}

/** The link of a share token, on this editor's own address. */
function linkOf(token: string): string {
  return `${window.location.origin}${window.location.pathname}${shareFragment({ kind: "shared", token })}`;
}

/** Copy a link to the clipboard ("Copied" once it is there). */
function CopyLinkButton({ store, url, primary = false }: { store: EditorStore; url: string; primary?: boolean }) {
  const [copied, setCopied] = useState(false);
  const copy = () => {
    navigator.clipboard?.writeText(url).then(
      () => setCopied(true),
      () => store.notify("the browser refused the clipboard: select the link and copy it", "error"),
    );
  };
  return (
    <button type="button" className={primary ? "bs-primary" : undefined} data-testid="share-copy" onClick={copy}>
      {copied ? "Copied" : "Copy link"}
    </button>
  );
}

/**
 * A link to the model as it is (by server id, or the whole document in the fragment), to copy.
 * Escape, the shade or Close closes it.
 */
function LinkDialog({ store, link, onClose }: { store: EditorStore; link: { url: string; kind: string }; onClose: () => void }) {
  return (
    <Dialog label="Share" title="Share" className="bs-share" testId="share-dialog" onClose={onClose}>
      <p>
        {link.kind === "model"
          ? "This link opens the saved model from this server, with its parameters and plots, ready to run."
          : "This link carries the whole model (parameters and plots included): it opens on any BondStudio server, nothing is stored."}{" "}
        It opens read-only; "Make a copy" there to edit.
      </p>
      <input className="bs-share-url" readOnly value={link.url} data-testid="share-url" data-kind={link.kind} onFocus={(e) => e.target.select()} />
      <div className="bs-share-actions">
        <CopyLinkButton store={store} url={link.url} primary />
        <span className="bs-muted">{link.url.length} characters</span>
      </div>
    </Dialog>
  );
}

/**
 * With accounts on, a saved model is shared by links the server makes: read-only, revocable,
 * expiring after the days chosen or never. The token of a new link is shown once, here; the
 * model's links are listed with their state and a Revoke button.
 */
function ShareLinksDialog({ store, modelId, revision, onClose }: { store: EditorStore; modelId: string; revision?: number; onClose: () => void }) {
  const [expiry, setExpiry] = useState<number | null>(null);
  const [made, setMade] = useState<ShareOut | null>(null);
  const [links, setLinks] = useState<ShareInfo[] | null>(null);
  const [busy, setBusy] = useState(false);

  const refresh = useCallback(async () => {
    try {
      setLinks(await sharesApi.list(modelId));
    } catch (e) {
      store.notify(`could not list the share links: ${(e as Error).message}`, "error");
    }
  }, [modelId, store]);
  useEffect(() => {
    void refresh();
  }, [refresh]);

  const make = async () => {
    setBusy(true);
    try {
      setMade(await sharesApi.create(modelId, { revision, expiresInDays: expiry }));
      await refresh();
    } catch (e) {
      store.notify(`could not make a share link: ${(e as Error).message}`, "error");
    } finally {
      setBusy(false);
    }
  };

  const revoke = async (id: string) => {
    try {
      await sharesApi.revoke(modelId, id);
      if (made?.id === id) setMade(null);
      await refresh();
      store.notify("The link is revoked: it opens nothing any more");
    } catch (e) {
      store.notify(`could not revoke the link: ${(e as Error).message}`, "error");
    }
  };

  const url = made ? linkOf(made.token) : "";
  return (
    <Dialog label="Share" title="Share" className="bs-share" testId="share-dialog" onClose={onClose}>
      <p>
        A share link opens this model read-only for whoever has it, signed in or not{revision ? ` (revision ${revision})` : " (always its latest revision)"}. You can
        revoke it at any time; "Take a copy" there saves a model of their own.
      </p>
      <div className="bs-share-actions">
        <label>
          The link{" "}
          <select data-testid="share-expiry" value={expiry ?? ""} onChange={(e) => setExpiry(e.target.value ? Number(e.target.value) : null)}>
            {EXPIRY_CHOICES.map((days) => (
              <option key={days ?? "never"} value={days ?? ""}>
                {expiryLabel(days)}
              </option>
            ))}
          </select>
        </label>
        <button type="button" className="bs-primary" data-testid="share-make-link" disabled={busy} onClick={() => void make()}>
          Make a link
        </button>
      </div>
      {made && (
        <>
          <p className="bs-muted">Copy it now: it is shown only this once (the server keeps no copy of it).</p>
          <input className="bs-share-url" readOnly value={url} data-testid="share-url" data-kind="shared" onFocus={(e) => e.target.select()} />
          <div className="bs-share-actions">
            {/* A new link, a new button: "Copied" is of the link shown. */}
            <CopyLinkButton key={made.id} store={store} url={url} />
          </div>
        </>
      )}
      <h3>Links of this model</h3>
      {links === null ? (
        <p className="bs-muted">Loading…</p>
      ) : links.length === 0 ? (
        <p className="bs-muted" data-testid="share-links-none">
          None yet.
        </p>
      ) : (
        <ul className="bs-share-links" data-testid="share-links">
          {links.map((l) => (
            <li key={l.id} data-testid="share-link-row" data-state={l.state}>
              <span>
                {l.revision ? `revision ${l.revision}` : "latest"}, made {l.created_at.slice(0, 16).replace("T", " ")}: {shareLinkState(l)}
              </span>{" "}
              {l.state === "open" && (
                <button type="button" data-testid="share-revoke" onClick={() => void revoke(l.id)}>
                  Revoke
                </button>
              )}
            </li>
          ))}
        </ul>
      )}
    </Dialog>
  );
}

/**
 * Share by link: the toolbar's Share button (a link to the model as it is: by server id when it
 * is saved and unchanged, else the whole document in the fragment), and, for a page opened from
 * such a link, the read-only banner with "Make a copy".
 */
export const Share = memo(function Share({ store, sync }: { store: EditorStore; sync: EngineSync }) {
  // `parameters` only so that the tuned count follows a slider pull.
  const { readOnly, name } = useEditorSelector(store, (s) => ({ readOnly: !!s.readOnly, name: s.doc.name, parameters: s.doc.parameters }));
  const tuned = store.tuned;
  // While following the teacher the follow banner is the one read-only badge (it has Take a private copy).
  const followingTeacher = useFollowing().mode === "follow";
  const [link, setLink] = useState<{ url: string; kind: string } | null>(null);
  const [links, setLinks] = useState<{ modelId: string; revision?: number } | null>(null);
  // Opened from a link the server made (#shared=): "Take a copy" saves a model of one's own.
  const [fromLink, setFromLink] = useState(false);
  // Someone not signed in looks at a share link (its token lets them run it): a copy needs an account.
  const account = useAccount();
  const signedOut = !!account?.me.auth && !account.me.user;
  const [askSignIn, setAskSignIn] = useState(false);

  useEffect(() => {
    const open = () => {
      const target = parseShareFragment(window.location.hash);
      if (target) void openTarget(store, sync, target).then((ok) => setFromLink(ok && target.kind === "shared"));
    };
    open();
    window.addEventListener("hashchange", open);
    return () => window.removeEventListener("hashchange", open);
  }, [store, sync]);

  const share = async () => {
    const { doc, saved } = store.getState();
    const t = await shareTargetFor(doc, saved, store.dirty);
    // With accounts on a saved model opens only for its owner: share it by a link the server makes.
    if (t.kind === "model" && saved && (await sharesApi.accountsOn())) {
      setLinks({ modelId: saved.id, revision: saved.opened });
      return;
    }
    if (t.kind === "too-large") {
      store.notify(`this model is too large to travel in a link (${t.length} characters); save it, then share`, "error");
      return;
    }
    setLink({ url: `${window.location.origin}${window.location.pathname}${shareFragment(t)}`, kind: t.kind });
  };

  const makeCopy = () => {
    sync.autoSimulate = false;
    window.history.replaceState(null, "", window.location.pathname + window.location.search);
    setFromLink(false);
    // A copy is new work: unsaved until saved (as a new model), kept as a draft meanwhile.
    store.set({ readOnly: false, saved: null, baseline: "" });
    store.notify(`Your copy of ${name}: edit it, then Save`);
  };

  /** Of a model opened from a server's link: save it as a new model of one's own, and edit that. */
  const takeCopy = async () => {
    if (signedOut) {
      setAskSignIn(true);
      return;
    }
    const { doc } = store.getState();
    try {
      const m = await api.createModel(doc);
      sync.autoSimulate = false;
      window.history.replaceState(null, "", window.location.pathname + window.location.search);
      setFromLink(false);
      store.set({ readOnly: false });
      store.markSaved({ id: m.id, revision: m.revision });
      store.notify(`Saved your own copy of ${name}: edit it, then Save`);
    } catch (e) {
      if (e instanceof ApiError && e.status === 401) {
        setAskSignIn(true); // (the session ended meanwhile)
      } else {
        store.notify(`could not take a copy: ${(e as Error).message}`, "error");
      }
    }
  };

  const reset = () => {
    store.resetTuning();
    store.notify(`Back to the shared values of ${name}`);
    if (store.getState().result) void sync.simulate({ onlyPlotted: true });
  };

  return (
    <>
      {readOnly && !followingTeacher && (
        <span className="bs-readonly" data-testid="read-only" title="A shared model: its parameters can be tuned (nothing is saved); Make a copy to edit it">
          Read-only
          {tuned.length > 0 && (
            <>
              <span className="bs-tuned" data-testid="tuned" title={`Tuned: ${tuned.join(", ")}`}>
                {tuned.length === 1 ? `${tuned[0]} tuned` : `${tuned.length} parameters tuned`}
              </span>
              <button type="button" data-testid="reset-tuning" title="Put every parameter back to its shared value" onClick={reset}>
                Reset
              </button>
            </>
          )}
          {fromLink ? (
            <button type="button" className="bs-primary" data-testid="take-copy" title="Save this model as a new model of your own, and edit that" onClick={() => void takeCopy()}>
              Take a copy
            </button>
          ) : (
            <button type="button" className="bs-primary" data-testid="make-copy" onClick={makeCopy}>
              Make a copy
            </button>
          )}
        </span>
      )}
      <button type="button" data-testid="share" title="A link that opens this model, ready to run" onClick={() => void share()}>
        Share
      </button>
      {askSignIn && <SignInToCopy store={store} onClose={() => setAskSignIn(false)} />}
      {links && <ShareLinksDialog store={store} modelId={links.modelId} revision={links.revision} onClose={() => setLinks(null)} />}
      {link && <LinkDialog store={store} link={link} onClose={() => setLink(null)} />}
    </>
  );
});
