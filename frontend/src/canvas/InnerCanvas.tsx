/**
 * The inner graph of an opened module, drawn read-only in a diagram of its own: the inner
 * elements and bonds as the model's canvas draws them (vector bonds double-lined, causal
 * strokes where the whole model's analysis placed them), and the module's ports as markers
 * wired to the inner elements they are. Nothing here changes the document.
 */

import {
  Background,
  BackgroundVariant,
  Controls,
  Handle,
  Position,
  ReactFlow,
  ReactFlowProvider,
  useInternalNode,
  type Edge,
  type EdgeProps,
  type Node,
  type NodeChange,
  type NodeProps,
} from "@xyflow/react";
import { memo, useCallback, useMemo, useState } from "react";
import { bondGlyph, LAYOUT_SCALE, type Box } from "../core/geometry";
import { innerAnalysis, type InnerGraph, type InnerView } from "../core/innerView";
import type { Library } from "../core/library";
import type { ModelDocument } from "../core/document";
import { BondEdgeView, type InnerEdgeData } from "./BondEdgeView";
import { ElementNodeView } from "./ElementNodeView";
import { KIND_COLOURS, toEdges, toNodes, type BondEdge, type ElementNode } from "./flowModel";
import { ModuleNodeView } from "./ModuleNodeView";
import { dict, own } from "../core/keys";

export const INNER_PREFIX = "inner-";

interface PortMarkerData extends Record<string, unknown> {
  name: string;
  dimension: number;
  inward: boolean;
  bonds: string[];
}
type PortMarkerNode = Node<PortMarkerData, "port">;

interface WireData extends Record<string, unknown> {
  dimension: number;
  /** The inner element's port the module port is (`p1` of an MTF), if any. */
  label: string | null;
}
type WireEdge = Edge<WireData, "wire">;

type InnerNode = ElementNode | PortMarkerNode;
type InnerEdge = BondEdge | WireEdge;

/** A port of the module, as a marker: its name and dimension; the outer bonds at it in its title. */
const PortMarkerView = memo(function PortMarkerView({ data, selected }: NodeProps<PortMarkerNode>) {
  return (
    <div
      className={`bs-inner-port${data.inward ? " inward" : " outward"}${data.dimension > 1 ? " vector" : ""}${selected ? " selected" : ""}`}
      data-testid={`${INNER_PREFIX}port-${data.name}`}
      data-port={data.name}
      title={`port ${data.name} [${data.dimension}]${data.bonds.length ? `: outer bond${data.bonds.length > 1 ? "s" : ""} ${data.bonds.join(", ")}` : ": no outer bond"}`}
    >
      <Handle type="target" position={Position.Top} className="bs-hidden-handle" isConnectable={false} />
      <span className="bs-inner-port-name">{data.name}</span>
      {data.dimension > 1 && <span className="bs-inner-port-dim">[{data.dimension}]</span>}
      <Handle type="source" position={Position.Bottom} className="bs-hidden-handle" isConnectable={false} />
    </div>
  );
});

function boxOf(node: ReturnType<typeof useInternalNode>): Box | null {
  const w = node?.measured?.width ?? 0;
  const h = node?.measured?.height ?? 0;
  if (!node || !w || !h) return null;
  const p = node.internals.positionAbsolute;
  return { cx: p.x + w / 2, cy: p.y + h / 2, width: w, height: h };
}

/** The dashed wire from a port marker to the inner element it is (double for a vector port). */
const WireEdgeView = memo(function WireEdgeView({ id, source, target, data }: EdgeProps<WireEdge>) {
  const from = boxOf(useInternalNode(source));
  const to = boxOf(useInternalNode(target));
  if (!from || !to || !data) return null;
  const g = bondGlyph(from, to, null);
  if (!g) return null;
  return (
    <g className="bs-inner-wire" data-testid={`${INNER_PREFIX}wire-${id.slice("wire:".length)}`}>
      {data.dimension > 1 ? (
        <>
          <path d={g.line} stroke={KIND_COLOURS.unknown} strokeWidth={6} fill="none" strokeDasharray="7 5" />
          <path d={g.line} stroke="#fcfcfd" strokeWidth={2} fill="none" />
        </>
      ) : (
        <path d={g.line} stroke={KIND_COLOURS.unknown} strokeWidth={2.5} fill="none" strokeDasharray="7 5" />
      )}
      {data.label && (
        <text x={g.labelAt.x} y={g.labelAt.y} className="bs-bond-label" textAnchor="middle" dominantBaseline="middle" fill={KIND_COLOURS.unknown}>
          {data.label}
        </text>
      )}
    </g>
  );
});

const nodeTypes = { element: ElementNodeView, module: ModuleNodeView, port: PortMarkerView };
const edgeTypes = { bond: BondEdgeView, wire: WireEdgeView };

export interface InnerCanvasProps {
  inner: InnerGraph;
  view: InnerView;
  library: Library;
  /** The model's submodels: a module nested inside takes its ports from there. */
  modules: ModelDocument["modules"];
  selected: string | null;
  onSelect: (id: string | null) => void;
  /** Double-click on a module nested inside: open it. */
  onOpen: (id: string) => void;
}

function InnerFlow({ inner, view, library, modules, selected, onSelect, onOpen }: InnerCanvasProps) {
  const [measured, setMeasured] = useState<Record<string, { width: number; height: number }>>({});
  const graph = useMemo(() => ({ ...view.doc, modules }), [view, modules]);
  const analysis = useMemo(() => innerAnalysis(inner), [inner]);
  const selection = useMemo(() => ({ elements: selected ? [selected] : [], bonds: [] }), [selected]);

  const nodes = useMemo<InnerNode[]>(() => {
    const elements = toNodes(graph, selection, analysis, measured, library).map((n) => ({
      ...n,
      draggable: false,
      data: { ...n.data, testPrefix: INNER_PREFIX, readOnly: true },
    }));
    const ports: PortMarkerNode[] = view.ports.map((p) => ({
      id: p.id,
      type: "port",
      position: { x: p.position.x * LAYOUT_SCALE, y: p.position.y * LAYOUT_SCALE },
      draggable: false,
      selected: selected === p.id,
      data: { name: p.name, dimension: p.dimension, inward: p.inward, bonds: p.bonds },
      ...(own(measured, p.id) ? { measured: own(measured, p.id) } : {}),
    }));
    return [...elements, ...ports];
  }, [graph, selection, analysis, measured, library, view, selected]);

  const edges = useMemo<InnerEdge[]>(() => {
    const bonds = toEdges(graph, { elements: [], bonds: [] }, analysis).map((e) => ({
      ...e,
      selectable: false,
      data: { ...e.data!, testPrefix: INNER_PREFIX, note: own(view.notes, e.id), via: own(view.bends, e.id) } as BondEdge["data"] & InnerEdgeData,
    }));
    const known = new Set(view.doc.elements.map((e) => e.id));
    const wires: WireEdge[] = view.ports
      .filter((p) => known.has(p.element))
      .map((p) => ({
        id: `wire:${p.name}`,
        type: "wire",
        source: p.side === "left" ? p.id : p.element,
        target: p.side === "left" ? p.element : p.id,
        selectable: false,
        data: { dimension: p.dimension, label: p.elementPort },
      }));
    return [...bonds, ...wires];
  }, [graph, analysis, view]);

  const onNodesChange = useCallback((changes: NodeChange<InnerNode>[]) => {
    const sizes = dict<{ width: number; height: number }>();
    for (const c of changes) if (c.type === "dimensions" && c.dimensions) sizes[c.id] = c.dimensions;
    if (!Object.keys(sizes).length) return;
    setMeasured((m) => {
      const changed = Object.entries(sizes).some(([id, d]) => {
        const was = own(m, id);
        return !was || Math.abs(was.width - d.width) > 0.5 || Math.abs(was.height - d.height) > 0.5;
      });
      return changed ? dict([...Object.entries(m), ...Object.entries(sizes)]) : m;
    });
  }, []);

  return (
    <ReactFlow<InnerNode, InnerEdge>
      nodes={nodes}
      edges={edges}
      nodeTypes={nodeTypes}
      edgeTypes={edgeTypes}
      onNodesChange={onNodesChange}
      onNodeClick={(_, n) => onSelect(n.id)}
      onNodeDoubleClick={(_, n) => n.type === "module" && onOpen(n.id)}
      onPaneClick={() => onSelect(null)}
      nodesDraggable={false}
      nodesConnectable={false}
      edgesFocusable={false}
      deleteKeyCode={null}
      selectionKeyCode={null}
      multiSelectionKeyCode={null}
      zoomOnDoubleClick={false}
      fitView
      fitViewOptions={{ padding: 0.08, maxZoom: 1.3 }}
      minZoom={0.1}
      maxZoom={4}
      proOptions={{ hideAttribution: true }}
      disableKeyboardA11y
    >
      <Background variant={BackgroundVariant.Dots} gap={25} size={1.2} color="#d8dbe3" />
      <Controls showInteractive={false} />
    </ReactFlow>
  );
}

/** The inner graph with its own diagram state (apart from the model's canvas and its viewport). */
export const InnerCanvas = memo(function InnerCanvas(props: InnerCanvasProps) {
  return (
    <ReactFlowProvider>
      <InnerFlow {...props} />
    </ReactFlowProvider>
  );
});
