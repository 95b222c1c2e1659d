import { Handle, Position, type NodeProps } from "@xyflow/react";
import { memo, type CSSProperties } from "react";
import type { BlockPort, ElementNode } from "./flowModel";
import "./modules.css";

/** Where a port marker sits on the block's border (CSS), from its side and its place along it. */
function markerStyle(p: BlockPort): CSSProperties {
  const at = `${(p.at * 100).toFixed(2)}%`;
  switch (p.side) {
    case "left":
      return { left: 0, top: at };
    case "right":
      return { left: "100%", top: at };
    case "top":
      return { left: at, top: 0 };
    case "bottom":
      return { left: at, top: "100%" };
  }
}

/**
 * A module on the canvas: one block with its id and type, and its ports as labelled markers on
 * its border. A bond drawn from a marker starts at that port; one dropped on a marker ends there.
 * Double-click opens the module's inner graph. The two handles sit hidden at the centre, as for
 * every element (bonds are drawn by BondEdgeView, to the ports).
 */
function ModuleNodeViewImpl({ id, data, selected }: NodeProps<ElementNode>) {
  const block = data.module!;
  const lit = (data as { highlight?: boolean }).highlight;
  const cls = ["bs-node", "bs-module", selected ? "selected" : "", data.problem ? `problem-${data.problem}` : "", lit ? "lit" : ""]
    .filter(Boolean)
    .join(" ");
  // Tall and wide enough for the ports on its busiest sides (in em: presenter mode scales it).
  const tp = data.testPrefix ?? "";
  // Room at the sides for the longest port label there (0.82em monospace: about 0.5em a letter).
  const labelRoom = (side: string) => Math.max(0, ...block.ports.filter((p) => p.side === side).map((p) => p.name.length)) * 0.5 + 1.4;
  const style: CSSProperties = {
    minHeight: `${Math.max(4.2, 1.7 * block.rows + 1.2)}em`,
    minWidth: `${Math.max(8, 4 * block.columns + 2)}em`,
    paddingLeft: `${labelRoom("left")}em`,
    paddingRight: `${labelRoom("right")}em`,
    paddingTop: block.ports.some((p) => p.side === "top") ? "1.5em" : undefined,
    paddingBottom: block.ports.some((p) => p.side === "bottom") ? "1.5em" : undefined,
  };
  return (
    <div
      className={cls}
      style={style}
      data-testid={`${tp}element-${id}`}
      data-element-id={id}
      data-type={data.type}
      data-module="true"
      data-highlight={lit ? "true" : undefined}
      title={`${data.label}: ${block.typeLabel}${data.description ? ` — ${data.description}` : ""}. Double-click (or Enter) to open it.`}
    >
      <Handle type="target" position={Position.Top} className="bs-hidden-handle" isConnectable={false} />
      <div className="bs-module-title">
        <span className="bs-module-id">{data.label}</span>
        <span className="bs-module-type">{block.typeLabel}</span>
      </div>
      {block.ports.map((p) => (
        <div
          key={p.name}
          className={`bs-port side-${p.side}${p.bonds > 0 ? " bonded" : ""}${p.dimension > 1 ? " vector" : ""}`}
          style={markerStyle(p)}
          data-testid={`${tp}port-${id}-${p.name}`}
          data-port={p.name}
          data-side={p.side}
        >
          <span
            className="bs-port-marker nodrag nopan"
            data-testid={`${tp}port-marker-${id}-${p.name}`}
            data-connect-from={data.readOnly ? undefined : id}
            data-connect-port={data.readOnly ? undefined : p.name}
            title={`port ${p.name} [${p.dimension}]: ${p.description}${data.readOnly ? "" : " Drag from here to draw a bond from this port."}`}
          />
          <span className="bs-port-label">{p.name}</span>
        </div>
      ))}
      <Handle type="source" position={Position.Bottom} className="bs-hidden-handle" isConnectable={false} />
      {!data.readOnly && (
        <div className="bs-knob nodrag nopan" data-testid={`connect-${id}`} data-connect-from={id} title="Drag to another element to draw a bond from the first free port" />
      )}
    </div>
  );
}

export const ModuleNodeView = memo(ModuleNodeViewImpl);
