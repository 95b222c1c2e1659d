/**
 * The bond-graph canvas. Every call to @xyflow/react lives in this folder. Our store is the
 * source of truth: the canvas draws the document and sends the user's gestures back as commands
 * (move, select, bond, drop from the palette); xyflow only keeps what it measures.
 */

import {
  Background,
  BackgroundVariant,
  Controls,
  ReactFlow,
  ReactFlowProvider,
  useReactFlow,
  type EdgeChange,
  type NodeChange,
} from "@xyflow/react";
import "@xyflow/react/dist/style.css";
import { memo, useCallback, useEffect, useMemo, useRef, useState, type ComponentType } from "react";
import { addBond, addElement, CommandError, GRID, moveElements, snap } from "../core/commands";
import { positionOf, type ModelDocument, type Point } from "../core/document";
import { freeSpot } from "../core/layout";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";
import { BondEdgeView } from "./BondEdgeView";
import { ElementNodeView } from "./ElementNodeView";
import { ModuleNodeView } from "./ModuleNodeView";
import { fromFlow, LAYOUT_SCALE, toEdges, toNodes, type ElementNode, type BondEdge } from "./flowModel";
import { overlayEdges, overlayNodes } from "./overlay";
import { dict, own } from "../core/keys";

/** What the rest of the editor may ask of the canvas. */
export interface CanvasController {
  fitView(): void;
  zoomIn(): void;
  zoomOut(): void;
  /** The flow position at the centre of the visible canvas (where a key-picked element goes). */
  centre(): Point;
}

export const PALETTE_MIME = "application/x-bondstudio-type";

const nodeTypes = { element: ElementNodeView, module: ModuleNodeView };
const edgeTypes = { bond: BondEdgeView };

/** Offset from the drop point to a new node's top-left corner, so it lands centred. */
const DROP_OFFSET = { x: 2 * GRID, y: GRID };

/** A box's size on the canvas before it is measured (document units): a junction, or an element. */
const UNMEASURED = { junction: { width: 32, height: 32 }, element: { width: 76, height: 36 } };

/**
 * Where an element dropped at `at` (document units, snapped) goes: there, or the nearest free
 * grid point when its box would cover another element's (core/layout.ts freeSpot).
 */
function dropSpot(doc: ModelDocument, type: string, at: Point, measured: Record<string, { width: number; height: number }>): Point {
  const sizeOf = (id: string, t: string) => {
    const m = own(measured, id);
    return m ? { width: m.width / LAYOUT_SCALE, height: m.height / LAYOUT_SCALE } : t === "0" || t === "1" ? UNMEASURED.junction : UNMEASURED.element;
  };
  const taken = doc.elements.flatMap((e) => {
    const p = positionOf(doc, e.id);
    return p ? [{ ...p, ...sizeOf(e.id, e.type) }] : [];
  });
  return freeSpot({ ...at, ...sizeOf("", type) }, taken, GRID, 6);
}

interface Connecting {
  from: string;
  /** The module port the bond is drawn from, when the gesture started on a port marker. */
  fromPort: string | null;
  start: Point;
  at: Point;
}

interface CanvasProps {
  store: EditorStore;
  onReady?: (c: CanvasController) => void;
  /** Laid over the canvas (inside its frame): the inner view of an opened module. */
  overlay?: ComponentType<{ store: EditorStore }>;
}

function CanvasInner({ store, onReady, overlay: Overlay }: CanvasProps) {
  const { elements, bonds, layout, selection, analysis, library, armedType, overlay } = useEditorSelector(store, (s) => ({
    elements: s.doc.elements,
    bonds: s.doc.bonds,
    layout: s.doc.layout,
    selection: s.selection,
    analysis: s.analysis,
    library: s.library,
    armedType: s.armedType,
    overlay: s.overlay,
  }));
  const flow = useReactFlow();
  const [measured, setMeasured] = useState<Record<string, { width: number; height: number }>>({});
  const [connecting, setConnecting] = useState<Connecting | null>(null);
  const wrapper = useRef<HTMLDivElement>(null);

  // Only the graph and its layout matter here: a parameter change does not redraw the canvas.
  const graph = useMemo(() => ({ ...store.getState().doc, elements, bonds, layout }), [store, elements, bonds, layout]);
  const nodes = useMemo(
    () => overlayNodes(toNodes(graph, selection, analysis, measured, library), overlay),
    [graph, selection, analysis, measured, overlay, library],
  );
  const edges = useMemo(() => overlayEdges(toEdges(graph, selection, analysis), overlay), [graph, selection, analysis, overlay]);

  useEffect(() => {
    onReady?.({
      fitView: () => void flow.fitView({ padding: 0.06, maxZoom: 1.5, duration: 200 }),
      zoomIn: () => void flow.zoomIn({ duration: 150 }),
      zoomOut: () => void flow.zoomOut({ duration: 150 }),
      centre: () => {
        const r = wrapper.current?.getBoundingClientRect();
        if (!r) return { x: 0, y: 0 };
        return fromFlow(flow.screenToFlowPosition({ x: r.left + r.width / 2, y: r.top + r.height / 2 }));
      },
    });
  }, [flow, onReady]);

  const fail = (e: unknown) => {
    if (e instanceof CommandError) store.notify(e.message, "error");
    else throw e;
  };

  const onNodesChange = useCallback(
    (changes: NodeChange<ElementNode>[]) => {
      const sizes = dict<{ width: number; height: number }>();
      const moves = dict<Point>();
      let dragging = false;
      let dragEnded = false;
      let sel: { id: string; selected: boolean }[] = [];
      for (const c of changes) {
        if (c.type === "dimensions" && c.dimensions) sizes[c.id] = c.dimensions;
        else if (c.type === "position" && c.position) {
          moves[c.id] = fromFlow(c.position);
          if (c.dragging) dragging = true;
          else dragEnded = true;
        } else if (c.type === "position" && c.dragging === false) dragEnded = true;
        else if (c.type === "select") sel.push({ id: c.id, selected: c.selected });
      }
      // Only a real change of size makes new nodes (else a re-measure could feed itself).
      if (Object.keys(sizes).length) {
        setMeasured((m) => {
          const changed = Object.entries(sizes).some(([id, d]) => {
            const was = own(m, id);
            return !was || Math.abs(was.width - d.width) > 0.5 || Math.abs(was.height - d.height) > 0.5;
          });
          return changed ? dict([...Object.entries(m), ...Object.entries(sizes)]) : m;
        });
      }
      if (Object.keys(moves).length) {
        if (dragging && !store.inGesture) store.beginGesture("Move");
        store.apply("Move", (d) => moveElements(d, moves));
      }
      if (dragEnded && store.inGesture) store.endGesture();
      if (sel.length) {
        const cur = new Set(store.getState().selection.elements);
        for (const s of sel) {
          if (s.selected) cur.add(s.id);
          else cur.delete(s.id);
        }
        store.select({ elements: [...cur], bonds: store.getState().selection.bonds });
        sel = [];
      }
    },
    [store],
  );

  const onEdgesChange = useCallback(
    (changes: EdgeChange<BondEdge>[]) => {
      const cur = new Set(store.getState().selection.bonds);
      let changed = false;
      for (const c of changes) {
        if (c.type === "select") {
          changed = true;
          if (c.selected) cur.add(c.id);
          else cur.delete(c.id);
        }
      }
      if (changed) store.select({ elements: store.getState().selection.elements, bonds: [...cur] });
    },
    [store],
  );

  // Drawing a bond: press on an element's knob, release over another element.
  useEffect(() => {
    const onDown = (e: PointerEvent) => {
      const knob = (e.target as HTMLElement | null)?.closest?.("[data-connect-from]") as HTMLElement | null;
      if (!knob || e.button !== 0) return;
      e.preventDefault();
      e.stopPropagation();
      const r = knob.getBoundingClientRect();
      const start = { x: r.left + r.width / 2, y: r.top + r.height / 2 };
      setConnecting({ from: knob.dataset.connectFrom!, fromPort: knob.dataset.connectPort ?? null, start, at: { x: e.clientX, y: e.clientY } });
    };
    const el = wrapper.current;
    el?.addEventListener("pointerdown", onDown, true);
    return () => el?.removeEventListener("pointerdown", onDown, true);
  }, []);

  useEffect(() => {
    if (!connecting) return;
    const onMove = (e: PointerEvent) => setConnecting((c) => (c ? { ...c, at: { x: e.clientX, y: e.clientY } } : c));
    const onUp = (e: PointerEvent) => {
      const { from, fromPort } = connecting;
      setConnecting(null);
      const hit = document.elementFromPoint(e.clientX, e.clientY) as HTMLElement | null;
      const target = hit?.closest?.("[data-element-id]") as HTMLElement | null;
      const to = target?.dataset.elementId;
      if (!to || to === from) return;
      // Released over a module's port: the bond ends at that port.
      const toPort = (hit?.closest?.("[data-port]") as HTMLElement | null)?.dataset.port ?? null;
      try {
        const id = store.apply("Add bond", (d) => {
          const r = addBond(d, store.getState().library, from, to, undefined, { fromPort, toPort });
          return { doc: r.doc, result: r.id };
        });
        if (id) store.select({ bonds: [id] });
      } catch (err) {
        fail(err);
      }
    };
    window.addEventListener("pointermove", onMove);
    window.addEventListener("pointerup", onUp, { once: true });
    return () => {
      window.removeEventListener("pointermove", onMove);
      window.removeEventListener("pointerup", onUp);
    };
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [connecting?.from]);

  const place = (type: string, at: Point) => {
    try {
      const id = store.apply(`Add ${type}`, (d) => {
        const p = fromFlow(at);
        const spot = dropSpot(d, type, snap({ x: p.x - DROP_OFFSET.x, y: p.y - DROP_OFFSET.y }), measured);
        const r = addElement(d, library, type, spot);
        return { doc: r.doc, result: r.id };
      });
      if (id) store.select({ elements: [id] });
    } catch (err) {
      fail(err);
    }
  };

  const onDrop = (e: React.DragEvent) => {
    const type = e.dataTransfer.getData(PALETTE_MIME);
    if (!type) return;
    e.preventDefault();
    place(type, flow.screenToFlowPosition({ x: e.clientX, y: e.clientY }));
  };

  const onPaneClick = (e: React.MouseEvent) => {
    if (armedType) {
      place(armedType, flow.screenToFlowPosition({ x: e.clientX, y: e.clientY }));
      store.set({ armedType: null });
    } else {
      store.select({});
    }
  };

  return (
    <div
      ref={wrapper}
      className={`bs-canvas${armedType ? " armed" : ""}`}
      data-testid="canvas"
      onDragOver={(e) => {
        if (e.dataTransfer.types.includes(PALETTE_MIME)) {
          e.preventDefault();
          e.dataTransfer.dropEffect = "copy";
        }
      }}
      onDrop={onDrop}
    >
      <ReactFlow<ElementNode, BondEdge>
        nodes={nodes}
        edges={edges}
        nodeTypes={nodeTypes}
        edgeTypes={edgeTypes}
        onNodesChange={onNodesChange}
        onEdgesChange={onEdgesChange}
        onPaneClick={onPaneClick}
        onNodeDoubleClick={(_, node) => (node.type === "module" ? store.openModuleView([node.id]) : store.inspect(node.id))}
        nodesConnectable={false}
        snapToGrid
        snapGrid={[GRID * LAYOUT_SCALE, GRID * LAYOUT_SCALE]}
        deleteKeyCode={null}
        selectionKeyCode="Shift"
        multiSelectionKeyCode={["Control", "Meta", "Shift"]}
        zoomOnDoubleClick={false}
        minZoom={0.2}
        maxZoom={4}
        proOptions={{ hideAttribution: true }}
        elevateEdgesOnSelect
        disableKeyboardA11y // keys are ours (core/actions.ts): arrows move the selection once
      >
        <Background variant={BackgroundVariant.Dots} gap={GRID * LAYOUT_SCALE} size={1.5} />
        <Controls showInteractive={false} />
      </ReactFlow>
      {Overlay && <Overlay store={store} />}
      {connecting && (
        <svg className="bs-connecting" data-testid="connecting-line">
          <line x1={connecting.start.x} y1={connecting.start.y} x2={connecting.at.x} y2={connecting.at.y} />
        </svg>
      )}
    </div>
  );
}

/** The canvas with its own xyflow provider. */
export const Canvas = memo(function Canvas(props: CanvasProps) {
  return (
    <ReactFlowProvider>
      <CanvasInner {...props} />
    </ReactFlowProvider>
  );
});
