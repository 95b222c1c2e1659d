import { PALETTE_MIME } from "../canvas/Canvas";
import { isModuleType, paletteKeys } from "../core/library";
import type { EditorStore } from "../core/store";
import { memo } from "react";
import { useEditorSelector } from "../hooks/useEditor";

/** The element palette, built from the server's element library (GET /api/elements). */
export const Palette = memo(function Palette({ store }: { store: EditorStore }) {
  const { library, libraryOrder, armedType } = useEditorSelector(store, (s) => ({ library: s.library, libraryOrder: s.libraryOrder, armedType: s.armedType }));
  const keys = paletteKeys(libraryOrder);
  if (libraryOrder.length === 0) return <nav className="bs-palette" data-testid="palette">Loading elements…</nav>;
  // The primitive elements, then the module types (a block with ports), as the library lists them.
  const primitives = libraryOrder.filter((type) => !isModuleType(library[type]));
  const modules = libraryOrder.filter((type) => isModuleType(library[type]));
  const item = (type: string) => {
    const t = library[type];
    return (
      <button
        key={type}
        type="button"
        className={`bs-palette-item cat-${t.category}${armedType === type ? " armed" : ""}`}
        data-testid={`palette-${type}`}
        draggable
        title={`${t.name}: ${t.description ?? ""}${keys[type] ? ` (key ${keys[type].toUpperCase()})` : ""}`}
        onDragStart={(e) => {
          e.dataTransfer.setData(PALETTE_MIME, type);
          e.dataTransfer.effectAllowed = "copy";
        }}
        onClick={() => store.set({ armedType: armedType === type ? null : type })}
      >
        <span className="bs-palette-type">{type}</span>
        <span className="bs-palette-name">{t.name}</span>
        {keys[type] && <kbd>{keys[type].toUpperCase()}</kbd>}
      </button>
    );
  };
  return (
    <nav className="bs-palette" data-testid="palette" aria-label="Element palette">
      {primitives.map(item)}
      {modules.length > 0 && (
        <div className="bs-palette-group" role="group" aria-label="Modules" data-testid="palette-modules">
          <h4 className="bs-palette-heading">Modules</h4>
          {modules.map(item)}
        </div>
      )}
      <p className="bs-palette-hint">Drag onto the canvas, or press its key and click where it goes.</p>
    </nav>
  );
});
