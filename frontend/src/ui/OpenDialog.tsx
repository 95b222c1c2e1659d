/**
 * The Open dialog (Open…): a search field (focused as the dialog opens), your saved models first,
 * then the model library, each with a small picture of its graph. A saved model is renamed and
 * moved to the trash from its row (asked first, with Undo after); Escape cancels the rename or
 * the question, a second Escape closes the dialog. A library model opened here runs at once, as
 * a share link does.
 *
 * The list's order and the search are core/openDialog.ts; the pictures core/thumbnail.ts. Every
 * model text is rendered as React text.
 */

import { useCallback, useEffect, useRef, useState, type FormEvent } from "react";
import { api } from "../api/client";
import type { EngineSync } from "../api/sync";
import type { LibraryEntry, SavedModelInfo } from "../api/wire";
import { serializeDocument } from "../core/convert";
import { openEntries, type OpenEntry } from "../core/openDialog";
import type { EditorStore } from "../core/store";
import { useEscape } from "../hooks/useEscape";
import { Dialog } from "./Dialog";
import { mayDiscard, openLibraryModel, openSaved } from "./Documents";
import { Thumbnail } from "./Thumbnail";
import "./openDialog.css";

/** A saved model's row is doing one of these, or nothing. */
type RowMode = { id: string; mode: "rename" | "delete" } | null;

/** The open document follows a rename of the saved model it came from (so its next save keeps the new name). */
function followRename(store: EditorStore, id: string, name: string): void {
  const { saved, doc } = store.getState();
  if (saved?.id !== id || doc.name === name) return;
  const clean = !store.dirty;
  store.edit("Rename the model", (d) => ({ ...d, name }));
  if (clean) store.set({ baseline: serializeDocument(store.getState().doc) });
}

/** The new name of a saved model, in its row; Escape cancels the rename (the dialog stays open). */
function RenameForm({ model, onDone, onCancel }: { model: SavedModelInfo; onDone: (name: string) => Promise<void>; onCancel: () => void }) {
  const [name, setName] = useState(model.name);
  useEscape(onCancel);
  const submit = (e: FormEvent) => {
    e.preventDefault();
    void onDone(name);
  };
  return (
    <form className="bs-open-inline" onSubmit={submit}>
      <input
        value={name}
        maxLength={200}
        autoFocus
        aria-label={`New name of ${model.name}`}
        data-testid="rename-input"
        onChange={(e) => setName(e.target.value)}
        onFocus={(e) => e.target.select()}
      />
      <button type="submit" className="bs-primary" data-testid="rename-save" disabled={!name.trim()}>
        Rename
      </button>
      <button type="button" onClick={onCancel}>
        Cancel
      </button>
    </form>
  );
}

/** "Move to the trash?" in a saved model's row; Escape cancels it (the dialog stays open). */
function DeleteQuestion({ model, onDelete, onCancel }: { model: SavedModelInfo; onDelete: () => Promise<void>; onCancel: () => void }) {
  useEscape(onCancel);
  return (
    <span className="bs-open-inline" role="group" aria-label={`Move ${model.name} to the trash?`}>
      <span>Move to the trash?</span>
      <button type="button" className="bs-danger" data-testid={`confirm-delete-${model.id}`} autoFocus onClick={() => void onDelete()}>
        Move to trash
      </button>
      <button type="button" onClick={onCancel}>
        Cancel
      </button>
    </span>
  );
}

function SavedRow({
  model,
  mode,
  setMode,
  onPick,
  onRename,
  onDelete,
}: {
  model: SavedModelInfo;
  mode: RowMode;
  setMode: (m: RowMode) => void;
  onPick: () => void;
  onRename: (name: string) => Promise<void>;
  onDelete: () => Promise<void>;
}) {
  const here = mode?.id === model.id ? mode.mode : null;
  // As a rename or the question closes (its field gone, the focus with it), the focus goes back
  // to the row's button that opened it; not when another row's rename has just taken it.
  const tools = useRef<HTMLSpanElement>(null);
  const was = useRef(here);
  useEffect(() => {
    const lost = document.activeElement === null || document.activeElement === document.body;
    if (here === null && was.current !== null && lost) tools.current?.querySelector<HTMLElement>(`[data-testid="${was.current}-${model.id}"]`)?.focus();
    was.current = here;
  }, [here, model.id]);
  return (
    <li className="bs-open-row" data-testid="open-entry" data-kind="saved" data-name={model.name}>
      <button type="button" className="bs-open-pick" data-testid={`saved-${model.id}`} onClick={onPick}>
        <Thumbnail sketch={model.sketch} name={model.name} />
        <span className="bs-open-text">
          <b className="bs-open-name">{model.name}</b>
          <span className="bs-muted">
            revision {model.revision} · {new Date(model.updated_at).toLocaleString()}
          </span>
        </span>
      </button>
      {here === "rename" && <RenameForm model={model} onDone={onRename} onCancel={() => setMode(null)} />}
      {here === "delete" && <DeleteQuestion model={model} onDelete={onDelete} onCancel={() => setMode(null)} />}
      {here === null && (
        <span className="bs-open-tools" ref={tools}>
          <button type="button" data-testid={`rename-${model.id}`} title={`Rename ${model.name}`} onClick={() => setMode({ id: model.id, mode: "rename" })}>
            Rename
          </button>
          <button type="button" data-testid={`delete-${model.id}`} title={`Move ${model.name} to the trash (it can be restored)`} onClick={() => setMode({ id: model.id, mode: "delete" })}>
            Delete
          </button>
        </span>
      )}
    </li>
  );
}

function LibraryRow({ model, onPick }: { model: LibraryEntry; onPick: () => void }) {
  return (
    <li className="bs-open-row" data-testid="open-entry" data-kind="library" data-name={model.name}>
      <button type="button" className="bs-open-pick" data-testid={`library-${model.name}`} onClick={onPick}>
        <Thumbnail sketch={model.sketch} name={model.title} />
        <span className="bs-open-text">
          <span>
            <b className="bs-open-name">{model.title}</b> <code>{model.name}</code>
          </span>
          <span className="bs-muted bs-open-description">
            {model.elements} elements, {model.bonds} bonds. {model.description}
          </span>
        </span>
      </button>
    </li>
  );
}

/** The saved models (with their sketches) and the library, and what changes them. */
function useModels() {
  const [library, setLibrary] = useState<LibraryEntry[] | null>(null);
  const [saved, setSaved] = useState<SavedModelInfo[] | null>(null);
  const [error, setError] = useState<string | null>(null);
  const reload = useCallback(() => api.models({ sketches: true }).then(setSaved, (e) => setError((e as Error).message)), []);
  useEffect(() => {
    api.library().then(setLibrary, (e) => setError((e as Error).message));
    void reload();
  }, [reload]);
  return { library, saved, setSaved, error, setError, reload };
}

/** The Open dialog: search, your saved models first, then the library; rename and delete (to the trash) in place. */
export function OpenDialog({ store, sync, onClose }: { store: EditorStore; sync?: EngineSync; onClose: () => void }) {
  const { library, saved, setSaved, error, setError, reload } = useModels();
  const [query, setQuery] = useState("");
  const [mode, setMode] = useState<RowMode>(null);
  const [trashed, setTrashed] = useState<SavedModelInfo | null>(null);

  const pick = async (f: () => Promise<void>) => {
    if (!mayDiscard(store)) return;
    onClose();
    await f();
  };
  const rename = async (m: SavedModelInfo, name: string) => {
    try {
      const renamed = await api.renameModel(m.id, name);
      setSaved((list) => list?.map((x) => (x.id === m.id ? { ...x, name: renamed.name } : x)) ?? null);
      followRename(store, m.id, renamed.name);
      setMode(null);
      setError(null);
    } catch (e) {
      setError(`could not rename ${m.name}: ${(e as Error).message}`);
    }
  };
  const remove = async (m: SavedModelInfo) => {
    try {
      await api.deleteModel(m.id);
      setSaved((list) => list?.filter((x) => x.id !== m.id) ?? null);
      setTrashed(m);
      setMode(null);
    } catch (e) {
      setError(`could not delete ${m.name}: ${(e as Error).message}`);
    }
  };
  const restore = async (m: SavedModelInfo) => {
    try {
      await api.restoreModel(m.id);
      setTrashed(null);
      await reload();
    } catch (e) {
      setError(`could not restore ${m.name}: ${(e as Error).message}`);
    }
  };

  const entries = openEntries(saved, library, query);
  const mine = entries.filter((e): e is Extract<OpenEntry, { kind: "saved" }> => e.kind === "saved");
  const shipped = entries.filter((e): e is Extract<OpenEntry, { kind: "library" }> => e.kind === "library");
  return (
    <Dialog label="Open a model" title="Open a model" className="bs-open" testId="open-dialog" onClose={onClose}>
      <input
        autoFocus
        type="search"
        className="bs-open-search"
        placeholder="Search by name or description"
        aria-label="Search the models"
        data-testid="open-search"
        value={query}
        onChange={(e) => setQuery(e.target.value)}
      />
      {error && <p className="bs-error">{error}</p>}
      {trashed && (
        <p className="bs-open-undo" role="status" data-testid="open-trashed">
          <span>
            Moved <b>{trashed.name}</b> to the trash.
          </span>
          <button type="button" data-testid="open-undo-delete" onClick={() => void restore(trashed)}>
            Undo
          </button>
        </p>
      )}
      <h3>Your models</h3>
      <ul className="bs-open-list" data-testid="open-saved">
        {saved === null && <li className="bs-muted">Loading…</li>}
        {saved?.length === 0 && <li className="bs-muted">Nothing saved yet: Save keeps the model on this server.</li>}
        {saved && saved.length > 0 && mine.length === 0 && <li className="bs-muted">None of your models matches.</li>}
        {mine.map(({ key, model }) => (
          <SavedRow
            key={key}
            model={model}
            mode={mode}
            setMode={setMode}
            onPick={() => void pick(() => openSaved(store, model.id))}
            onRename={(name) => rename(model, name)}
            onDelete={() => remove(model)}
          />
        ))}
      </ul>
      <h3>Library</h3>
      <ul className="bs-open-list" data-testid="open-library">
        {library === null && <li className="bs-muted">Loading…</li>}
        {library?.length === 0 && <li className="bs-muted">The library is empty.</li>}
        {library && library.length > 0 && shipped.length === 0 && <li className="bs-muted">No library model matches.</li>}
        {shipped.map(({ key, model }) => (
          <LibraryRow key={key} model={model} onPick={() => void pick(() => openLibraryModel(store, model.name, sync))} />
        ))}
      </ul>
    </Dialog>
  );
}
