import { useInternalNode, type EdgeProps } from "@xyflow/react";
import { memo } from "react";
import { bondGlyph, type Box } from "../core/geometry";
import { KIND_COLOURS, type BondEdge } from "./flowModel";

function boxOf(node: ReturnType<typeof useInternalNode>): Box | null {
  if (!node) return null;
  const w = node.measured?.width ?? 0;
  const h = node.measured?.height ?? 0;
  if (!w || !h) return null;
  const p = node.internals.positionAbsolute;
  return { cx: p.x + w / 2, cy: p.y + h / 2, width: w, height: h };
}

/** A bond: line, half-arrow at `to`, causal stroke at the end the analysis names. */
function BondEdgeViewImpl({ id, source, target, data, selected }: EdgeProps<BondEdge>) {
  const from = boxOf(useInternalNode(source));
  const to = boxOf(useInternalNode(target));
  if (!from || !to || !data) return null;
  const g = bondGlyph(from, to, data.stroke);
  if (!g) return null;
  const colour = KIND_COLOURS[data.kind];
  return (
    <g
      className={`bs-bond kind-${data.kind}${selected ? " selected" : ""}`}
      data-testid={`bond-${id}`}
      data-causality={data.stroke ?? "none"}
      data-kind={data.kind}
    >
      <path d={g.line} className="react-flow__edge-interaction" stroke="transparent" strokeWidth={22} fill="none" />
      {selected && <path d={g.line} stroke="#f5b700" strokeWidth={9} strokeLinecap="round" fill="none" opacity={0.55} />}
      {data.dimension > 1 ? (
        <>
          <path d={g.line} stroke={colour} strokeWidth={7} fill="none" />
          <path d={g.line} stroke="#fcfcfd" strokeWidth={2.5} fill="none" />
        </>
      ) : (
        <path d={g.line} stroke={colour} strokeWidth={3} fill="none" />
      )}
      <path d={g.halfArrow} stroke={colour} strokeWidth={3} fill="none" strokeLinecap="round" data-testid={`arrow-${id}`} />
      {g.stroke && (
        <path d={g.stroke} stroke={colour} strokeWidth={5} fill="none" strokeLinecap="round" data-testid={`stroke-${id}`} />
      )}
      {Math.hypot(g.end.x - g.start.x, g.end.y - g.start.y) > 56 && <text x={g.labelAt.x} y={g.labelAt.y} className="bs-bond-label" textAnchor="middle" dominantBaseline="middle" fill={colour}>
        {data.dimension > 1 ? `${id} [${data.dimension}]` : id}
      </text>}
    </g>
  );
}

export const BondEdgeView = memo(BondEdgeViewImpl);
