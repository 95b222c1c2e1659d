import { useInternalNode, type EdgeProps } from "@xyflow/react";
import { memo } from "react";
import { BOND_WIDTHS, glyphOptions, routedBondGlyph, vectorBondLines, vectorPolylineLines, type Box } from "../core/geometry";
import { portAnchor } from "../core/portLayout";
import { usePresenter } from "../hooks/usePresenter";
import { KIND_COLOURS, type BondEdge, type ElementNode } from "./flowModel";
import type { OverlayEdgeData } from "./overlay";

/**
 * Where a bond ends at a node: its box (the bond is clipped at the border), or at a module's
 * port, a small square around the port's point on the block's border (clear of its marker).
 */
function anchorOf(node: ReturnType<typeof useInternalNode<ElementNode>>, port: string | null, clearance: number): Box | null {
  if (!node) return null;
  const w = node.measured?.width ?? 0;
  const h = node.measured?.height ?? 0;
  if (!w || !h) return null;
  const p = node.internals.positionAbsolute;
  const box = { cx: p.x + w / 2, cy: p.y + h / 2, width: w, height: h };
  const placed = port ? node.data.module?.ports.find((q) => q.name === port) : undefined;
  return placed ? portAnchor(box, placed, clearance) : box;
}

/** Extra edge data of the inner view of a module (canvas/InnerCanvas.tsx). */
export interface InnerEdgeData {
  /** Put before the data-testid of every part, so the inner view's ids differ from the model's. */
  testPrefix?: string;
  /** Text after the bond's id: the component of a vector junction an inner bond attaches to. */
  note?: string;
  /** Points the bond bends at, around the nodes between its ends (from a layout). */
  via?: { x: number; y: number }[];
}

/** A bond: line, half-arrow at `to`, causal stroke at the end the analysis names. */
function BondEdgeViewImpl({ id, source, target, data, selected }: EdgeProps<BondEdge>) {
  const w = BOND_WIDTHS[usePresenter() ? "presenter" : "editor"];
  const from = anchorOf(useInternalNode<ElementNode>(source), data?.fromPort ?? null, w.port);
  const to = anchorOf(useInternalNode<ElementNode>(target), data?.toPort ?? null, w.port);
  if (!from || !to || !data) return null;
  const vector = data.dimension > 1;
  const inner = data as InnerEdgeData;
  const tp = inner.testPrefix ?? "";
  const g = routedBondGlyph(from, to, data.stroke, inner.via ?? [], glyphOptions(w, vector));
  if (!g) return null;
  const colour = KIND_COLOURS[data.kind];
  const o = data as OverlayEdgeData;
  const lit = o.highlight !== undefined;
  // A highlighted bond's stroke is drawn after the ones the procedure reached before it.
  const strokeStyle = lit ? { animationDelay: `${o.highlight! * 220}ms` } : undefined;
  const mid = { x: (g.start.x + g.end.x) / 2, y: (g.start.y + g.end.y) / 2 };
  // The glow and the selection's halo stand out around the line (both lines of a vector bond).
  const across = vector ? 3 * w.line : w.line;
  return (
    <g
      className={`bs-bond kind-${data.kind}${selected ? " selected" : ""}${lit ? " lit" : ""}${o.dim ? " dimmed" : ""}`}
      data-testid={`${tp}bond-${id}`}
      data-causality={data.stroke ?? "none"}
      data-kind={data.kind}
      data-highlight={lit ? "true" : undefined}
      data-mark={o.mark}
    >
      <path d={g.line} className="react-flow__edge-interaction" stroke="transparent" strokeWidth={22} fill="none" />
      {lit && <path d={g.line} className="bs-bond-glow" stroke="#7c3aed" strokeWidth={across + 9} strokeLinecap="round" fill="none" opacity={0.35} />}
      {selected && <path d={g.line} stroke="#f5b700" strokeWidth={across + 6} strokeLinecap="round" fill="none" opacity={0.55} />}
      {vector ? (
        (g.points ? vectorPolylineLines(g.points, w.line) : vectorBondLines(g.start, g.end, g.normal, w.line)).map((d, i) => (
          <path key={i} d={d} stroke={colour} strokeWidth={w.line} fill="none" className="bs-bond-line" />
        ))
      ) : (
        <path d={g.line} stroke={colour} strokeWidth={w.line} fill="none" className="bs-bond-line" />
      )}
      <path d={g.halfArrow} stroke={colour} strokeWidth={w.line} fill="none" strokeLinecap="round" data-testid={`${tp}arrow-${id}`} />
      {g.stroke && (
        <path d={g.stroke} stroke={colour} strokeWidth={w.stroke} fill="none" strokeLinecap="round" data-testid={`${tp}stroke-${id}`} className={lit ? "bs-stroke-new" : undefined} style={strokeStyle} />
      )}
      {o.editable &&
        (["from", "to"] as const).map((end) => {
          // Set in from the end a little, clear of the element's box.
          const sign = end === "from" ? 1 : -1;
          const q = end === "from" ? g.start : g.end;
          const p = { x: q.x + sign * g.direction.x * 8, y: q.y + sign * g.direction.y * 8 };
          return (
            <circle
              key={end}
              cx={p.x}
              cy={p.y}
              r={11}
              className={`bs-bond-end nodrag nopan${data.stroke === end ? " stroked" : ""}`}
              data-testid={`bond-end-${id}-${end}`}
              data-bond-end={end}
              data-bond-id={id}
            >
              <title>{`Place or remove the causal stroke at this end of ${id}`}</title>
            </circle>
          );
        })}
      {o.mark === "wrong" && (
        <g className="bs-bond-mark" data-testid={`mark-${id}`} transform={`translate(${mid.x} ${mid.y})`}>
          <circle r={10} fill="#d0021b" />
          <path d="M -4 -4 L 4 4 M 4 -4 L -4 4" stroke="#fff" strokeWidth={2.5} />
          <title>{o.reason}</title>
        </g>
      )}
      {Math.hypot(g.end.x - g.start.x, g.end.y - g.start.y) > 56 && <text x={g.labelAt.x} y={g.labelAt.y} className="bs-bond-label" textAnchor="middle" dominantBaseline="middle" fill={colour}>
        {vector ? `${id} [${data.dimension}]` : id}
        {inner.note ? ` ${inner.note}` : ""}
      </text>}
    </g>
  );
}

export const BondEdgeView = memo(BondEdgeViewImpl);
