import { memo, useEffect, useState } from "react";
import { api } from "../api/client";
import type { LibraryEntry } from "../api/wire";
import type { EngineSync } from "../api/sync";
import { figuresOf } from "../core/classroom";
import type { ModelDocument } from "../core/document";
import type { EditorStore } from "../core/store";
import { openLibraryModel } from "./Documents";
import { Dialog } from "./Dialog";
import "./classroom.css";

/**
 * A guided tour of the library: one model at a time, its description and the figures of the paper
 * it reproduces; "Open and run" opens it and runs it, so its plots (each titled with its figure)
 * are there to compare.
 */
export const Tour = memo(function Tour({ store, sync, onClose }: { store: EditorStore; sync: EngineSync; onClose: () => void }) {
  const [entries, setEntries] = useState<LibraryEntry[] | null>(null);
  const [at, setAt] = useState(0);
  const [doc, setDoc] = useState<ModelDocument | null>(null);
  const [error, setError] = useState<string | null>(null);
  useEffect(() => {
    api.library().then(setEntries, (e) => setError((e as Error).message));
  }, []);
  const entry = entries?.[at];
  useEffect(() => {
    if (!entry) return;
    let live = true;
    setDoc(null);
    api.libraryModel(entry.name).then(
      (d) => live && setDoc(d),
      (e) => live && setError((e as Error).message),
    );
    return () => {
      live = false;
    };
  }, [entry]);
  const open = async () => {
    if (!entry) return;
    if (store.dirty && !window.confirm("The model has unsaved changes. Discard them?")) return;
    onClose();
    // Ready to run: the first analysis without errors simulates; later edits follow as usual.
    await openLibraryModel(store, entry.name, sync);
  };
  const figures = doc ? figuresOf(doc) : [];
  return (
    <Dialog label="Tour of the library" title="Tour of the library" className="bs-tour" testId="tour" data={{ model: entry?.name }} onClose={onClose}>
      {error && <p className="bs-error">{error}</p>}
      {!entries && !error && <p className="bs-muted">Loading…</p>}
      {entry && (
        <>
          <h3 data-testid="tour-title">
            {at + 1}. {entry.title}
          </h3>
          <p data-testid="tour-description">{entry.description}</p>
          <p className="bs-muted">
            {entry.elements} elements, {entry.bonds} bonds, {entry.parameters} parameters.
          </p>
          {figures.length > 0 && (
            <>
              <p>Reproduces, from the paper:</p>
              <ul className="bs-tour-figures" data-testid="tour-figures">
                {figures.map((f) => (
                  <li key={f.figure} data-testid="tour-figure" data-figure={f.figure}>
                    <b>{f.figure}</b>: {f.plots.join(", ")}
                  </li>
                ))}
              </ul>
            </>
          )}
          <div className="bs-tour-nav">
            <button type="button" data-testid="tour-prev" disabled={at === 0} onClick={() => setAt(at - 1)}>
              ◀ Previous
            </button>
            <button type="button" data-testid="tour-next" disabled={at >= entries!.length - 1} onClick={() => setAt(at + 1)}>
              Next ▶
            </button>
            <span className="bs-muted">
              {at + 1} of {entries!.length}
            </span>
            <span className="bs-spacer" />
            <button type="button" className="bs-primary" data-testid="tour-open" onClick={() => void open()}>
              Open and run
            </button>
          </div>
        </>
      )}
    </Dialog>
  );
});

/** The toolbar's Tour button and its dialog. */
export const TourButton = memo(function TourButton({ store, sync }: { store: EditorStore; sync: EngineSync }) {
  const [shown, setShown] = useState(false);
  return (
    <>
      <button type="button" data-testid="tour-button" title="A guided tour of the library models" onClick={() => setShown(true)}>
        Tour
      </button>
      {shown && <Tour store={store} sync={sync} onClose={() => setShown(false)} />}
    </>
  );
});
