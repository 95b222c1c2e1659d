import { memo, useEffect, useState } from "react";
import { api } from "../api/client";
import type { EngineSync } from "../api/sync";
import { readDocument } from "../core/convert";
import { decodeDocument, parseShareFragment, shareFragment, shareTargetFor, type ShareTarget } from "../core/share";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";
import "./classroom.css";

/** Whether the page was opened from a share link (then no kept draft is restored over it). */
export function openedFromShareLink(): boolean {
  return typeof window !== "undefined" && parseShareFragment(window.location.hash) !== null;
}

async function openTarget(store: EditorStore, sync: EngineSync, target: ShareTarget): Promise<void> {
  try {
    let doc;
    if (target.kind === "doc") doc = await decodeDocument(target.data);
    else {
      const m = target.revision ? await api.openRevision(target.id, target.revision) : await api.openModel(target.id);
      doc = readDocument(m.document);
    }
    store.load(doc, { readOnly: true });
    // Ready to run: the first analysis without errors simulates by itself.
    sync.runWhenAnalysed();
    store.notify(`Opened the shared model ${doc.name} (read-only)`);
  } catch (e) {
    store.notify(`could not open the shared link: ${(e as Error).message}`, "error");
  }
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
  const [link, setLink] = useState<{ url: string; kind: string } | null>(null);
  const [copied, setCopied] = useState(false);

  useEffect(() => {
    const open = () => {
      const target = parseShareFragment(window.location.hash);
      if (target) void openTarget(store, sync, target);
    };
    open();
    window.addEventListener("hashchange", open);
    return () => window.removeEventListener("hashchange", open);
  }, [store, sync]);

  const share = async () => {
    const { doc, saved } = store.getState();
    const t = await shareTargetFor(doc, saved, store.dirty);
    if (t.kind === "too-large") {
      store.notify(`this model is too large to travel in a link (${t.length} characters); save it, then share`, "error");
      return;
    }
    setCopied(false);
    setLink({ url: `${window.location.origin}${window.location.pathname}${shareFragment(t)}`, kind: t.kind });
  };

  const makeCopy = () => {
    sync.autoSimulate = false;
    window.history.replaceState(null, "", window.location.pathname + window.location.search);
    // A copy is new work: unsaved until saved (as a new model), kept as a draft meanwhile.
    store.set({ readOnly: false, saved: null, baseline: "" });
    store.notify(`Your copy of ${name}: edit it, then Save`);
  };

  const reset = () => {
    store.resetTuning();
    store.notify(`Back to the shared values of ${name}`);
    if (store.getState().result) void sync.simulate({ onlyPlotted: true });
  };

  return (
    <>
      {readOnly && (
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
          <button type="button" className="bs-primary" data-testid="make-copy" onClick={makeCopy}>
            Make a copy
          </button>
        </span>
      )}
      <button type="button" data-testid="share" title="A link that opens this model, ready to run" onClick={() => void share()}>
        Share
      </button>
      {link && (
        <div className="bs-modal-back" onClick={() => setLink(null)}>
          <div className="bs-modal bs-share" role="dialog" aria-label="Share" data-testid="share-dialog" onClick={(e) => e.stopPropagation()}>
            <header>
              <h2>Share</h2>
              <button type="button" onClick={() => setLink(null)} aria-label="Close">
                ✕
              </button>
            </header>
            <p>
              {link.kind === "model"
                ? "This link opens the saved model from this server, with its parameters and plots, ready to run."
                : "This link carries the whole model (parameters and plots included): it opens on any BondStudio server, nothing is stored."}{" "}
              It opens read-only; "Make a copy" there to edit.
            </p>
            <input className="bs-share-url" readOnly value={link.url} data-testid="share-url" data-kind={link.kind} onFocus={(e) => e.target.select()} />
            <div className="bs-share-actions">
              <button
                type="button"
                className="bs-primary"
                data-testid="share-copy"
                onClick={() => {
                  navigator.clipboard?.writeText(link.url).then(
                    () => setCopied(true),
                    () => store.notify("the browser refused the clipboard: select the link and copy it", "error"),
                  );
                }}
              >
                {copied ? "Copied" : "Copy link"}
              </button>
              <span className="bs-muted">{link.url.length} characters</span>
            </div>
          </div>
        </div>
      )}
    </>
  );
});
