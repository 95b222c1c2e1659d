/**
 * The document's way in and out: open a library or saved model, save to the server, revisions,
 * download and upload. (The Open dialog itself is ui/OpenDialog.tsx.)
 */
import { useEffect, useState } from "react";
import { api, ApiError } from "../api/client";
import type { EngineSync } from "../api/sync";
import type { RevisionInfo } from "../api/wire";
import { DocumentError, parseDocument, readDocument, serializeDocument } from "../core/convert";
import { emptyDocument } from "../core/document";
import type { EditorStore } from "../core/store";
import { useEditor } from "../hooks/useEditor";
import { Dialog } from "./Dialog";

/** Ask before throwing away unsaved changes. */
export function mayDiscard(store: EditorStore): boolean {
  return !store.dirty || window.confirm("The model has unsaved changes. Discard them?");
}

/** Open a library model; with `sync`, run it at once (its first analysis without errors simulates, as a share link's does). */
export async function openLibraryModel(store: EditorStore, name: string, sync?: EngineSync): Promise<void> {
  try {
    const doc = readDocument(await api.libraryModel(name));
    store.load(doc);
    sync?.runWhenAnalysed();
    store.notify(`Opened library model ${name}`);
  } catch (e) {
    store.notify(`could not open ${name}: ${(e as Error).message}`, "error");
  }
}

export async function openSaved(store: EditorStore, id: string, revision?: number): Promise<void> {
  try {
    const m = revision ? await api.openRevision(id, revision) : await api.openModel(id);
    const doc = readDocument(m.document);
    // An old revision opened is a draft on top of the latest: saving makes it the next revision.
    // Share links to the revision on screen (`opened`), the next save follows the latest (`revision`).
    store.load(doc, { saved: { id: m.id, revision: m.revision, opened: m.opened_revision } });
    store.notify(`Opened ${m.name}, revision ${m.opened_revision}`);
  } catch (e) {
    store.notify(`could not open the saved model: ${(e as Error).message}`, "error");
  }
}

/** Save the document to the server: a new model, or the next revision of the one it came from. */
export async function saveToServer(store: EditorStore): Promise<void> {
  const { doc, saved, readOnly } = store.getState();
  if (readOnly) {
    store.notify("This shared model is read-only: nothing of it is saved. Make a copy to save your own.");
    return;
  }
  try {
    const m = saved ? await api.saveModel(saved.id, doc, saved.revision) : await api.createModel(doc);
    store.markSaved({ id: m.id, revision: m.revision });
    store.notify(`Saved ${m.name}, revision ${m.revision}`);
  } catch (e) {
    if (e instanceof ApiError && e.status === 409) {
      store.notify("someone saved this model since you opened it; open the latest revision, or download yours first", "error");
    } else {
      store.notify(`could not save: ${(e as Error).message}`, "error");
    }
  }
}

export function newDocument(store: EditorStore): void {
  if (!mayDiscard(store)) return;
  store.load(emptyDocument());
}

/** The revisions of the saved model the document came from. */
export function RevisionsDialog({ store, onClose }: { store: EditorStore; onClose: () => void }) {
  const { saved } = useEditor(store);
  const [revs, setRevs] = useState<RevisionInfo[] | null>(null);
  useEffect(() => {
    if (saved) api.revisions(saved.id).then(setRevs, (e) => store.notify((e as Error).message, "error"));
  }, [saved, store]);
  return (
    <Dialog label="Revisions" title="Revisions" testId="revisions-dialog" onClose={onClose}>
      {!saved && <p>This model is not saved on the server yet.</p>}
      <ul className="bs-list">
        {revs?.map((r) => (
          <li key={r.number}>
            <button
              type="button"
              data-testid={`revision-${r.number}`}
              onClick={() => {
                if (!saved || !mayDiscard(store)) return;
                onClose();
                void openSaved(store, saved.id, r.number);
              }}
            >
              <b>revision {r.number}</b> <span className="bs-muted">{new Date(r.created_at).toLocaleString()} · {r.size} bytes {r.message}</span>
            </button>
          </li>
        ))}
      </ul>
    </Dialog>
  );
}

/** Download the document as a JSON file. */
export function downloadDocument(store: EditorStore): void {
  const { doc } = store.getState();
  const url = URL.createObjectURL(new Blob([serializeDocument(doc)], { type: "application/json" }));
  const a = document.createElement("a");
  a.href = url;
  a.download = `${doc.name.replace(/[^\w.-]+/g, "_") || "model"}.json`;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** Read an uploaded JSON document into the editor. */
export async function uploadDocument(store: EditorStore, file: File): Promise<void> {
  if (!mayDiscard(store)) return;
  try {
    const doc = parseDocument(await file.text());
    store.load(doc, { baseline: "" });
    store.notify(`Opened ${file.name}`);
  } catch (e) {
    store.notify(e instanceof DocumentError ? `${file.name}: ${e.message}` : `could not read ${file.name}`, "error");
  }
}
