import { Handle, Position, type NodeProps } from "@xyflow/react";
import { memo } from "react";
import type { ElementNode } from "./flowModel";

/**
 * One element on the canvas: its label in bond-graph notation and a knob to drag a bond from.
 * The two handles sit hidden at the centre: bonds are drawn centre to centre, clipped at the box.
 */
function ElementNodeViewImpl({ id, data, selected }: NodeProps<ElementNode>) {
  const lit = (data as { highlight?: boolean }).highlight;
  const cls = ["bs-node", data.junction ? "bs-junction" : "bs-element", selected ? "selected" : "", data.problem ? `problem-${data.problem}` : "", lit ? "lit" : ""]
    .filter(Boolean)
    .join(" ");
  const tp = data.testPrefix ?? "";
  return (
    <div className={cls} data-testid={`${tp}element-${id}`} data-element-id={id} data-type={data.type} data-highlight={lit ? "true" : undefined} title={data.description ? `${id}: ${data.description}` : id}>
      <Handle type="target" position={Position.Top} className="bs-hidden-handle" isConnectable={false} />
      <span className="bs-node-label">{data.label}</span>
      {data.caption && <span className="bs-node-caption">{data.caption}</span>}
      <Handle type="source" position={Position.Bottom} className="bs-hidden-handle" isConnectable={false} />
      {!data.readOnly && <div className="bs-knob nodrag nopan" data-testid={`connect-${id}`} data-connect-from={id} title="Drag to another element to draw a bond" />}
    </div>
  );
}

export const ElementNodeView = memo(ElementNodeViewImpl);
