import { memo, useEffect, useState } from "react";
import { renameElement, setElementLabel, setElementParameter } from "../core/commands";
import { findElement, formatValue, parseValue, type Value } from "../core/document";
import { addPoint, bondsAtPort, modulePorts, moduleTypeLabel, removePoint, renamePoint, setPoint } from "../core/modules";
import { own } from "../core/keys";
import { fieldProblems } from "../core/problems";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";
import { Field, Locked } from "./Fields";
import "./modules.css";

const AXES = ["x", "y", "z"] as const;


/** A vector as three fields (x, y, z), each a number or an expression; commits on Enter or blur. */
function VectorField({ label, value, unit, testid, onCommit, onRename, onRemove, placeholder, description }: {
  label: string;
  value: Value[];
  unit: string;
  testid: string;
  /** The three values; an empty list when every field was emptied (the value is removed). */
  onCommit: (v: Value[]) => void;
  placeholder?: string[];
  description?: string;
  onRename?: (name: string) => void;
  onRemove?: () => void;
}) {
  const shown = value.map((v) => formatValue(v));
  const [text, setText] = useState(shown);
  const [name, setName] = useState(label);
  const key = shown.join("\u0000");
  useEffect(() => setText(key.split("\u0000")), [key]);
  useEffect(() => setName(label), [label]);
  const commit = () => {
    if (text.join("\u0000") === key) return;
    if (text.every((t) => t.trim() === "")) return onCommit([]);
    onCommit(text.map((t) => {
      const v = parseValue(t);
      return v === "" ? 0 : (v as Value);
    }));
  };
  return (
    <div className="bs-vector-field" data-testid={testid} title={description}>
      {onRename ? (
        <input
          className="bs-vector-name"
          data-testid={`${testid}-name`}
          value={name}
          spellCheck={false}
          title="Name of the point (and of its port)"
          onChange={(e) => setName(e.target.value)}
          onBlur={() => name.trim() !== label && onRename(name.trim())}
          onKeyDown={(e) => e.key === "Enter" && (e.target as HTMLInputElement).blur()}
        />
      ) : (
        <span className="bs-field-label">{label}</span>
      )}
      {AXES.map((a, i) => (
        <input
          key={a}
          data-testid={`${testid}-${a}`}
          aria-label={`${label} ${a}`}
          placeholder={placeholder?.[i] ?? a}
          value={text[i] ?? ""}
          spellCheck={false}
          onChange={(e) => setText((t) => t.map((x, j) => (j === i ? e.target.value : x)))}
          onBlur={commit}
          onKeyDown={(e) => {
            if (e.key === "Enter") {
              commit();
              (e.target as HTMLInputElement).blur();
            } else if (e.key === "Escape") setText(shown);
          }}
        />
      ))}
      <span className="bs-unit">{unit}</span>
      {onRemove && (
        <button type="button" className="bs-link" data-testid={`${testid}-remove`} title="Remove this point and its port" onClick={onRemove}>
          ✕
        </button>
      )}
    </div>
  );
}

/**
 * The side panel's form for a module element: its parameters (from the library's table, or a
 * user submodel's own), a RigidBody's points (each a port; adding one adds a port), its ports
 * with what is bonded there, and the way into its inner graph.
 */
export const ModuleForm = memo(function ModuleForm({ store, id }: { store: EditorStore; id: string }) {
  const { doc, library, analysis } = useEditorSelector(store, (s) => ({ doc: s.doc, library: s.library, analysis: s.analysis }));
  const element = findElement(doc, id);
  if (!element) return null;
  const spec = own(library, element.type);
  const sub = element.type === "module" && element.module ? own(doc.modules, element.module) : undefined;
  const params = element.parameters ?? {};
  const diags = analysis?.diagnostics;
  const ports = modulePorts(doc, library, element);
  const points = element.points ?? {};
  return (
    <div className="bs-inspector bs-module-form" data-testid="inspector" data-element={id} data-module="true">
      <h3>
        {spec?.name ?? `Module ${element.module ?? ""}`} <code>{moduleTypeLabel(element)}</code>
      </h3>
      {(spec?.description || sub?.description) && <p className="bs-muted">{spec?.description ?? sub?.description}</p>}
      <button type="button" className="bs-primary" data-testid="open-module" title="Show its inner graph (double-click the block, or O)" onClick={() => store.openModuleView([id])}>
        Open inner graph
      </button>
      <Locked store={store}>
        <Field
          label="id"
          testid="field-id"
          value={element.id}
          description="Name of the instance: its inner names, parameters and series start with it (link1__m)"
          onCommit={(t) => {
            if (store.edit("Rename element", (d) => renameElement(d, id, t.trim())) && findElement(store.getState().doc, t.trim())) {
              store.select({ elements: [t.trim()] });
            }
          }}
        />
        <Field label="label" testid="field-label" value={element.label ?? ""} placeholder={element.id} onCommit={(t) => store.edit("Set label", (d) => setElementLabel(d, id, t))} />
        <h4>Parameters</h4>
        {spec?.parameters.map((p) => {
          const value = params[p.name];
          const description = `${p.description}${(p.dimension ?? 1) > 1 ? ` A vector [x, y, z], or one value for all ${p.dimension}.` : ""}${p.required ? " Required." : ""}`;
          const label = `${p.name.replace(/_/g, " ")}${p.required ? " *" : ""}`;
          // A vector parameter given as a vector (or not given, with a vector default): x, y, z.
          if ((p.dimension ?? 1) > 1 && (Array.isArray(value) || (value === undefined && Array.isArray(p.default)))) {
            const vec = Array.isArray(value) ? (value as Value[]) : [];
            return (
              <VectorField
                key={p.name}
                label={label}
                value={vec.length === 3 ? vec : ["", "", ""]}
                unit={p.unit}
                testid={`param-${p.name}`}
                description={description}
                placeholder={Array.isArray(p.default) ? p.default.map((v) => formatValue(v)) : undefined}
                onCommit={(v) => store.edit(`Set ${p.name}`, (d) => setElementParameter(d, library, id, p.name, v.length ? v : ""))}
              />
            );
          }
          return (
            <Field
              key={p.name}
              label={label}
              testid={`param-${p.name}`}
              value={formatValue(value)}
              unit={p.unit}
              description={description}
              placeholder={p.default !== undefined && p.default !== null ? formatValue(p.default) : "none"}
              problems={fieldProblems(diags, id, p.name)}
              onCommit={(t) => store.edit(`Set ${p.name}`, (d) => setElementParameter(d, library, id, p.name, parseValue(t)))}
            />
          );
        })}
        {sub &&
          Object.entries(sub.parameters ?? {}).map(([name, p]) => (
            <Field
              key={name}
              label={name}
              testid={`param-${name}`}
              value={formatValue(params[name])}
              unit={p.unit}
              description={`${p.description ?? ""} Leave empty for the module's own value.`}
              placeholder={formatValue(p.value)}
              problems={fieldProblems(diags, id, name)}
              onCommit={(t) => store.edit(`Set ${name}`, (d) => setElementParameter(d, library, id, name, parseValue(t)))}
            />
          ))}
        {spec?.points && (
          <>
            <h4>
              Points <span className="bs-muted">(body frame, from the centre of mass; each is a port)</span>
            </h4>
            {Object.entries(points).map(([name, at]) => (
              <VectorField
                key={name}
                label={name}
                value={at}
                unit={spec.points!.unit}
                testid={`point-${name}`}
                onCommit={(v) => store.edit(`Move point ${name}`, (d) => setPoint(d, library, id, name, v))}
                onRename={(n) => store.edit(`Rename point ${name}`, (d) => renamePoint(d, library, id, name, n))}
                onRemove={() => store.edit(`Remove point ${name}`, (d) => removePoint(d, library, id, name))}
              />
            ))}
            <button
              type="button"
              data-testid="add-point"
              onClick={() => {
                store.edit("Add point", (d) => addPoint(d, library, id).doc);
              }}
            >
              + Add point
            </button>
          </>
        )}
      </Locked>
      <h4>Ports</h4>
      <ul className="bs-port-list" data-testid="module-ports">
        {ports.map((p) => {
          const bonds = bondsAtPort(doc, id, p.name);
          return (
            <li key={p.name} title={p.description} data-testid={`module-port-${p.name}`}>
              <code>{p.name}</code> <span className="bs-muted">[{p.dimension}]</span>{" "}
              {bonds.length ? bonds.map((b) => `${b.id} ${b.to === id ? `in from ${b.from}` : `out to ${b.to}`}`).join("; ") : <span className="bs-muted">free</span>}
            </li>
          );
        })}
      </ul>
      {spec?.causality_description && <p className="bs-muted">Causality: {spec.causality_description}</p>}
    </div>
  );
});
