import { memo, useEffect, useMemo, useState } from "react";
import { api } from "../api/client";
import { InnerCanvas } from "../canvas/InnerCanvas";
import { elementLabel, formatValue, type Bond } from "../core/document";
import { breadcrumb, innerView, portMarkerId, type InnerGraph } from "../core/innerView";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";
import "./modules.css";

type Loaded = { key: string; inner: InnerGraph } | { key: string; error: string } | null;

/** The outer bonds of the graph the opened instance sits in: the model's, or its parent module's. */
function outerBondsOf(docBonds: Bond[], parent: InnerGraph | null): Bond[] {
  return parent ? parent.bonds : docBonds;
}

/**
 * The inner graph of the opened module (store `openModule`), over the canvas: a breadcrumb
 * ("Model › link1 (RigidBody)"; a click or Esc goes back, the model's viewport as it was), the
 * read-only diagram (canvas/InnerCanvas.tsx) and what the selected inner element is.
 */
export const ModuleView = memo(function ModuleView({ store }: { store: EditorStore }) {
  const { open, doc, library } = useEditorSelector(store, (s) => ({ open: s.openModule, doc: s.doc, library: s.library }));
  const path = open?.path ?? null;
  const key = path ? path.join("/") : "";
  const [loaded, setLoaded] = useState<Loaded>(null);
  const [parent, setParent] = useState<InnerGraph | null>(null);
  const [selected, setSelected] = useState<string | null>(null);

  useEffect(() => {
    if (!path) return;
    const abort = new AbortController();
    setSelected(null);
    const [element, ...inside] = path;
    api.moduleInner(doc, element, inside, abort.signal).then(
      (inner) => setLoaded({ key, inner }),
      (e) => {
        if (!abort.signal.aborted) setLoaded({ key, error: (e as Error).message });
      },
    );
    // The graph the instance sits in, for the sides of its ports (only when nested).
    if (inside.length) {
      api.moduleInner(doc, element, inside.slice(0, -1), abort.signal).then(setParent, () => setParent(null));
    } else setParent(null);
    return () => abort.abort();
    // The document cannot change while a module is open (the store refuses edits).
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [key, doc]);

  const inner = loaded && loaded.key === key && "inner" in loaded ? loaded.inner : null;
  const error = loaded && loaded.key === key && "error" in loaded ? loaded.error : null;
  const view = useMemo(() => (inner ? innerView(inner, outerBondsOf(doc.bonds, parent)) : null), [inner, doc.bonds, parent]);
  if (!path) return null;

  const crumbs = breadcrumb(doc.name, inner, path);
  const picked = inner && selected ? inner.elements.find((e) => e.id === selected) ?? null : null;
  const pickedPort = inner && selected ? inner.ports.find((p) => portMarkerId(p.name) === selected) ?? null : null;
  return (
    <div className="bs-module-view" data-testid="module-view" data-path={key} data-status={inner ? "ok" : error ? "error" : "pending"}>
      <nav className="bs-breadcrumb" data-testid="breadcrumb" aria-label="Where you are">
        {crumbs.map((c, i) => (
          <span key={i} className="bs-crumb">
            {i > 0 && <span className="bs-crumb-sep">›</span>}
            {i < crumbs.length - 1 ? (
              <button type="button" className="bs-link" data-testid={`crumb-${i}`} onClick={() => store.closeModuleView(crumbs.length - 1 - i)}>
                {c}
              </button>
            ) : (
              <b data-testid={`crumb-${i}`}>{c}</b>
            )}
          </span>
        ))}
        <span className="bs-spacer" />
        <span className="bs-muted bs-readonly-note">Inner graph, read-only</span>
        <button type="button" data-testid="close-module" title="Back to the model (Esc)" onClick={() => store.closeModuleView(Infinity)}>
          ← Back (Esc)
        </button>
      </nav>
      {error && (
        <p className="bs-error bs-module-error" data-testid="module-error">
          Cannot open {path[path.length - 1]}: {error}
        </p>
      )}
      {!inner && !error && <p className="bs-muted bs-module-error">Opening {path[path.length - 1]}…</p>}
      {inner && view && (
        <div className="bs-module-body">
          <div className="bs-inner-canvas">
          <InnerCanvas
            key={key}
            inner={inner}
            view={view}
            library={library}
            modules={doc.modules}
            selected={selected}
            onSelect={setSelected}
            onOpen={(id) => store.openModuleView([...path, id])}
          />
          </div>
          <aside className={`bs-module-info${picked || pickedPort ? " picked" : ""}`} data-testid="module-info">
            {picked ? (
              <>
                <h4>
                  <code>{elementLabel(picked)}</code>
                </h4>
                {picked.description && <p>{picked.description}</p>}
                {Object.entries(picked.parameters ?? {}).map(([k, v]) => (
                  <p key={k} className="bs-module-law">
                    <span className="bs-muted">{k.replace(/_/g, " ")}</span> <code>{formatValue(v)}</code>
                  </p>
                ))}
                {inner.storage?.[picked.id] && <p className="bs-muted">Storage in {inner.storage[picked.id]} causality.</p>}
                <p className="bs-muted">
                  In the results: <code>{inner.prefix + picked.id}</code>
                </p>
              </>
            ) : pickedPort ? (
              <>
                <h4>Port {pickedPort.name}</h4>
                <p>
                  The inner element <code>{pickedPort.element}</code>
                  {pickedPort.port ? ` (port ${pickedPort.port})` : ""}, dimension {pickedPort.dimension}; outer bond
                  {pickedPort.bonds.length === 1 ? "" : "s"}: {pickedPort.bonds.join(", ") || "none"}.
                </p>
              </>
            ) : (
              <>
                <h4>{inner.description || `${inner.element} (${inner.type})`}</h4>
                <p className="bs-muted">
                  {inner.elements.length} elements, {inner.bonds.length} bonds, {inner.ports.length} ports.{" "}
                  {inner.analysed ? "Strokes from the analysis of the whole model." : "No causality yet: the model's analysis is not complete."}
                  {" "}Click an element to see its law.
                </p>
              </>
            )}
          </aside>
        </div>
      )}
    </div>
  );
});
