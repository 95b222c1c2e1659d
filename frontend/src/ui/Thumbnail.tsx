import { memo, useMemo } from "react";
import type { GraphSketch } from "../api/wire";
import { thumbnailShapes } from "../core/thumbnail";

/**
 * A model's graph drawn small (the Open dialog): core/thumbnail.ts' shapes as SVG elements. Only
 * numbers reach the picture; the model's name is its accessible label, set as a React attribute.
 */
export const Thumbnail = memo(function Thumbnail({ sketch, name, width = 96, height = 64 }: { sketch: GraphSketch | null | undefined; name: string; width?: number; height?: number }) {
  const s = useMemo(() => thumbnailShapes(sketch, width, height), [sketch, width, height]);
  return (
    <svg className="bs-thumbnail" xmlns="http://www.w3.org/2000/svg" width={s.width} height={s.height} viewBox={`0 0 ${s.width} ${s.height}`} role="img" aria-label={`The graph of ${name}`} data-testid="thumbnail">
      <rect x={0.5} y={0.5} width={s.width - 1} height={s.height - 1} rx={4} fill="#fafbfc" stroke="#d6dae0" />
      {s.bonds.map((b, i) => (
        <line key={`b${i}`} x1={b.x1} y1={b.y1} x2={b.x2} y2={b.y2} stroke="#5b6472" strokeWidth={1.2} strokeLinecap="round" />
      ))}
      {s.nodes.map((n, i) =>
        n.junction ? (
          <circle key={`n${i}`} cx={n.x} cy={n.y} r={s.mark.radius} fill="#1f2933" />
        ) : (
          <rect key={`n${i}`} x={n.x - s.mark.halfWidth} y={n.y - s.mark.halfHeight} width={2 * s.mark.halfWidth} height={2 * s.mark.halfHeight} rx={1.2} fill="#fff" stroke="#1f2933" strokeWidth={0.9} />
        ),
      )}
      {s.nodes.length === 0 && <line x1={s.width * 0.3} y1={s.height / 2} x2={s.width * 0.7} y2={s.height / 2} stroke="#d6dae0" strokeDasharray="3 3" />}
      {s.more && <text x={s.width - 5} y={s.height - 5} textAnchor="end" fontSize={9} fill="#5b6472">…</text>}
    </svg>
  );
});
