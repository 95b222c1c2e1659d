import { memo, useRef } from "react";
import {
  renameElement,
  reverseBonds,
  setDomain,
  setElementInitial,
  setElementLabel,
  setElementParameter,
  setModelParameter,
  setName,
  swapPorts,
} from "../core/commands";
import { INTEGRATORS, integratorNamed, type Diagnostic } from "../api/wire";
import { findBond, findElement, formatValue, parseValue, type ModelDocument, type Parameter, type ParameterValue, type Value } from "../core/document";
import { DOMAINS, domainOf, domainUnit, isDomain, stateUnit } from "../core/domains";
import { offeredParameter, unknownNames } from "../core/newParameter";
import { timeText, TIME_SCALES_SHOWN } from "../core/endTime";
import { parameterGroups, type ElementType } from "../core/library";
import { own } from "../core/keys";
import { isModule } from "../core/modules";
import { fieldProblems } from "../core/problems";
import { valueWithUnit } from "../core/units";
import { seriesOf } from "../core/results";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";
import { Field, Locked } from "./Fields";
import { ModuleForm } from "./ModuleInspector";
import { ChartView } from "./Plots";

const plural = (n: number, word: string) => `${n} ${word}${n === 1 ? "" : "s"}`;

/**
 * Under a field that names parameters no one has defined: a button per name, "create parameter
 * F0", which adds it (with the unit and slider range `make` gives it) as one undo step.
 */
function CreateParameters({ store, problems, known, make }: { store: EditorStore; problems: Diagnostic[]; known: Record<string, Parameter>; make: (name: string) => Parameter }) {
  const names = unknownNames(problems, known);
  if (names.length === 0) return null;
  return (
    <div className="bs-create-parameters">
      {names.map((name) => (
        <button
          key={name}
          type="button"
          className="bs-create-parameter"
          data-testid="create-parameter"
          data-name={name}
          onClick={() => store.edit(`Create parameter ${name}`, (d) => setModelParameter(d, name, make(name)))}
        >
          create parameter <code>{name}</code>
        </button>
      ))}
    </div>
  );
}

function ElementForm({ store, id }: { store: EditorStore; id: string }) {
  const { doc, library, analysis, focus } = useEditorSelector(store, (s) => ({ doc: s.doc, library: s.library, analysis: s.analysis, focus: s.focusRequest }));
  /** The number each field held before a name was typed over it (`${id} ${field}`): a new parameter's value. */
  const replaced = useRef(new Map<string, ParameterValue>());
  const element = findElement(doc, id);
  if (!element) return null;
  if (isModule(element, library)) return <ModuleForm store={store} id={id} />;
  const spec: ElementType | undefined = own(library, element.type);
  const diags = analysis?.diagnostics;
  const params = element.parameters ?? {};
  const domain = domainOf(doc);
  const focusToken = focus && focus.element === id ? focus.n : undefined;
  const groups = spec ? parameterGroups(spec) : [];
  const remember = (field: string, old: ParameterValue | null | undefined) => {
    if (typeof old === "number") replaced.current.set(`${id} ${field}`, old);
  };
  const offer = (field: string, text: string, unit: string | undefined, fallback: ParameterValue | null | undefined) => (name: string) =>
    offeredParameter({ name, text, unit, domain, replaced: replaced.current.get(`${id} ${field}`) ?? fallback, usedBy: `${id} ${field.replace(/_/g, " ")}` });
  return (
    <div className="bs-inspector" data-testid="inspector" data-element={id}>
      <h3>
        {spec?.name ?? element.type} <code>{element.type}</code>
      </h3>
      {spec?.description && <p className="bs-muted">{spec.description}</p>}
      <Locked store={store}>
        <Field
          label="id"
          testid="field-id"
          value={element.id}
          focusToken={groups.length === 0 ? focusToken : undefined}
          description="Name used in expressions (e.g. JA.f) and on the canvas when there is no label"
          onCommit={(t) => {
            store.edit("Rename element", (d) => renameElement(d, id, t.trim()));
            const nowId = t.trim();
            if (findElement(store.getState().doc, nowId)) store.select({ elements: [nowId] });
          }}
        />
        {element.type !== "0" && element.type !== "1" && (
          <Field
            label="label"
            testid="field-label"
            value={element.label ?? ""}
            placeholder={element.id}
            onCommit={(t) => store.edit("Set label", (d) => setElementLabel(d, id, t))}
          />
        )}
        {spec &&
          groups.map((group, index) => {
            const active = group.find((p) => own(params, p.name) !== undefined) ?? group[0];
            const problems = fieldProblems(diags, id, active.name);
            const text = formatValue(own(params, active.name));
            return (
              <div key={group.map((g) => g.name).join("|")} className="bs-param-group">
                {group.length > 1 && (
                  <select
                    data-testid={`choice-${group[0].choice}`}
                    value={active.name}
                    onChange={(e) => {
                      const next = group.find((g) => g.name === e.target.value)!;
                      const v = next.default ?? (next.kind === "law" ? "0" : 1);
                      store.edit("Choose law", (d) => setElementParameter(d, library, id, next.name, v as number | string));
                    }}
                  >
                    {group.map((g) => (
                      <option key={g.name} value={g.name}>
                        {g.name.replace(/_/g, " ")}
                      </option>
                    ))}
                  </select>
                )}
                <Field
                  label={active.name.replace(/_/g, " ")}
                  testid={`param-${active.name}`}
                  value={text}
                  unit={domainUnit(active.unit, domain)}
                  focusToken={index === 0 ? focusToken : undefined}
                  description={active.description + (active.variables.length ? ` Variables: ${active.variables.join(", ")}.` : "")}
                  placeholder={active.default !== undefined && active.default !== null ? String(active.default) : ""}
                  problems={problems}
                  onCommit={(t) => {
                    // "5 N/mm" in a stiffness shown in N/m is 5000 (a domain's units; generic names no unit)
                    const typed = domain === "generic" ? ({ kind: "none" } as const) : valueWithUnit(t, domainUnit(active.unit, domain));
                    if (typed.kind === "wrong") {
                      store.notify(`${id} ${active.name.replace(/_/g, " ")}: ${typed.message}`, "error");
                      return;
                    }
                    remember(active.name, own(params, active.name));
                    const v = typed.kind === "value" ? typed.value : parseValue(t);
                    store.edit(`Set ${active.name}`, (d) => setElementParameter(d, library, id, active.name, v));
                  }}
                />
                <CreateParameters store={store} problems={problems} known={doc.parameters} make={offer(active.name, text, active.unit, active.default)} />
              </div>
            );
          })}
        {(element.type === "Se" || element.type === "Sf") && <SourceDirection doc={doc} id={id} effort={element.type === "Se"} />}
        {spec?.state && (
          <>
            <StorageCausalityField store={store} id={id} element={element} />
            <Field
              label={`initial ${spec.state}`}
              testid="field-initial"
              value={formatValue(element.initial)}
              unit={domain === "generic" ? undefined : stateUnit(spec.state, domain)}
              placeholder="0"
              problems={fieldProblems(diags, id, "initial")}
              description={`Initial ${spec.state === "p" ? "momentum" : "displacement"} of the state`}
              onCommit={(t) => {
                remember("initial", typeof element.initial === "number" ? element.initial : null);
                store.edit("Set initial state", (d) => setElementInitial(d, id, parseValue(t) as Value | Value[] | ""));
              }}
            />
            <CreateParameters
              store={store}
              problems={fieldProblems(diags, id, "initial")}
              known={doc.parameters}
              make={offer("initial", formatValue(element.initial), spec.state === "p" ? "effort*time" : "flow*time", null)}
            />
          </>
        )}
        {spec && spec.ports.length >= 2 && (
          <p className="bs-ports" data-testid="ports">
            Ports:{" "}
            {doc.bonds
              .filter((b) => b.from === id || b.to === id)
              .map((b) => `${b.from === id ? b.from_port : b.to_port} on ${b.id} (${b.from === id ? "out to " + b.to : "in from " + b.from})`)
              .join("; ") || "no bonds yet"}{" "}
            <button type="button" data-testid="swap-ports" onClick={() => store.apply("Swap ports", (d) => swapPorts(d, id))}>
              Swap p1 ↔ p2
            </button>
          </p>
        )}
      </Locked>
      {spec?.causality_description && <p className="bs-muted">Causality: {spec.causality_description}</p>}
    </div>
  );
}

/** Under a source's value: it imposes that value on its bond as drawn (reversing the bond reverses it). */
function SourceDirection({ doc, id, effort }: { doc: ModelDocument; id: string; effort: boolean }) {
  const bond = doc.bonds.find((b) => b.from === id || b.to === id);
  if (!bond) return null;
  const what = effort ? "effort" : "flow";
  const inward = bond.to === id;
  return (
    <p className={inward ? "bs-warning" : "bs-muted"} data-testid="source-direction" data-inward={inward ? "true" : "false"}>
      Imposes its {what} on bond {bond.id} as drawn ({bond.from} → {bond.to}): a positive {what}{" "}
      {inward ? "takes power in (the bond points into the source); reverse the bond for a source that delivers power" : "delivers power along the bond"}. Reversing the bond reverses the source.
    </p>
  );
}

/** A storage element's causality chosen by hand: integral preferred (the default), or fixed, or derivative. */
function StorageCausalityField({ store, id, element }: { store: EditorStore; id: string; element: ModelDocument["elements"][number] }) {
  const c = element.causality;
  const value = c ? `${c.kind}-${c.strength ?? "preferred"}` : "";
  return (
    <label className="bs-field">
      <span>causality</span>
      <select
        data-testid="storage-causality"
        value={value}
        onChange={(e) =>
          store.apply("Set causality", (d) => ({
            ...d,
            elements: d.elements.map((el) => {
              if (el.id !== id) return el;
              const { causality: _old, ...rest } = el;
              void _old;
              if (!e.target.value) return rest;
              const [kind, strength] = e.target.value.split("-") as ["integral" | "derivative", "fixed" | "preferred"];
              return { ...rest, causality: { kind, strength } };
            }),
          }))
        }
      >
        <option value="">integral preferred (default)</option>
        <option value="integral-fixed">integral, fixed</option>
        <option value="derivative-preferred">derivative preferred</option>
        <option value="derivative-fixed">derivative, fixed</option>
      </select>
    </label>
  );
}

function BondForm({ store, id }: { store: EditorStore; id: string }) {
  const { doc, analysis, result, exercise } = useEditorSelector(store, (s) => ({ doc: s.doc, analysis: s.analysis, result: s.result, exercise: s.overlay?.mode === "exercise" }));
  const signals = [`${id}.e`, `${id}.f`, `${id}.P`];
  const has = result && signals.every((sig) => seriesOf(result, sig));
  const bond = findBond(doc, id);
  if (!bond) return null;
  const stroke = own(analysis?.causality, id);
  return (
    <div className="bs-inspector" data-testid="inspector" data-bond={id}>
      <h3>
        Bond <code>{id}</code>
      </h3>
      <p>
        Power from <b>{bond.from}</b>
        {bond.from_port ? ` (${bond.from_port})` : ""} to <b>{bond.to}</b>
        {bond.to_port ? ` (${bond.to_port})` : ""}.
      </p>
      <p data-testid="bond-causality">
        {exercise ? "Exercise: place its causal stroke yourself." : stroke ? `Causal stroke at the ${stroke === "to" ? bond.to : bond.from} end (${stroke}).` : "Causality not assigned."}
      </p>
      {!exercise && bond.causality && (
        <p data-testid="bond-override">
          Stroke {bond.causality.strength === "preferred" ? "preferred" : "fixed by hand"} at {bond.causality.stroke === "to" ? bond.to : bond.from}.{" "}
          <button
            type="button"
            data-testid="bond-override-free"
            onClick={() =>
              store.apply("Free the stroke", (d) => ({
                ...d,
                bonds: d.bonds.map((b) => {
                  if (b.id !== id) return b;
                  const { causality: _old, ...rest } = b;
                  void _old;
                  return rest;
                }),
              }))
            }
          >
            Free it
          </button>
        </p>
      )}
      <p className="bs-muted">
        Variables: <code>{id}.e</code>, <code>{id}.f</code>, <code>{id}.P</code>
      </p>
      <Locked store={store}>
          <button type="button" data-testid="reverse-bond" onClick={() => store.apply("Reverse bond", (d) => reverseBonds(d, [id]))}>
            Reverse direction (X)
          </button>
      </Locked>
      {has ? (
        <div className="bs-bond-charts">
          {signals.map((sig, i) => (
            <ChartView
              key={sig}
              plot={{ title: sig, signals: [sig] }}
              result={result!}
              index={i}
              seq={0}
              height={150}
              testid={`bond-chart-${sig}`}
              viewerTime={null}
              onCursor={(t) => t !== null && store.set({ cursorTime: t, cursorSource: "plot" })}
            />
          ))}
        </div>
      ) : (
        <p className="bs-muted">Run the model to see this bond's effort, flow and power over time.</p>
      )}
    </div>
  );
}

function ModelForm({ store }: { store: EditorStore }) {
  const { doc, choice } = useEditorSelector(store, (s) => ({ doc: s.doc, choice: s.endTimeChoice }));
  return (
    <div className="bs-inspector" data-testid="inspector" data-model>
      <h3>Model</h3>
      <Locked store={store}>
        <Field label="name" testid="field-model-name" value={doc.name} onCommit={(t) => t.trim() && store.edit("Rename model", (d) => setName(d, t.trim()))} />
        <Field
          label="end time"
          unit="s"
          testid="field-t_end"
          value={String(doc.simulation.t_end)}
          onCommit={(t) => {
            const v = Number(t);
            if (v > 0) store.edit("Set end time", (d) => ({ ...d, simulation: { ...d.simulation, t_end: v } }));
            else store.notify("end time must be a number above 0", "error");
          }}
        />
        {choice && choice.t_end === doc.simulation.t_end && (
          <p className="bs-muted bs-end-time-choice" data-testid="end-time-choice">
            Chosen from the time constants: about {TIME_SCALES_SHOWN} × the slowest, {timeText(choice.slowest)}.
          </p>
        )}
        <Field
          label="points"
          testid="field-points"
          value={String(doc.simulation.points)}
          onCommit={(t) => {
            const v = Number(t);
            if (Number.isInteger(v) && v >= 2) store.edit("Set points", (d) => ({ ...d, simulation: { ...d.simulation, points: v } }));
            else store.notify("points must be a whole number from 2", "error");
          }}
        />
        <label className="bs-field" title="The integrator a run uses">
          <span className="bs-field-label">method</span>
          <span className="bs-field-input">
            <select
              data-testid="field-method"
              value={doc.simulation.method}
              onChange={(e) => {
                const method = integratorNamed(e.target.value);
                if (method) store.edit("Set method", (d) => ({ ...d, simulation: { ...d.simulation, method } }));
              }}
            >
              {INTEGRATORS.map((m) => (
                <option key={m} value={m}>
                  {m}
                </option>
              ))}
            </select>
          </span>
        </label>
        <label className="bs-field" title="The physical domain of the bonds: the units efforts, flows and element parameters are shown in">
          <span className="bs-field-label">domain</span>
          <span className="bs-field-input">
            <select
              data-testid="field-domain"
              value={domainOf(doc)}
              onChange={(e) => {
                const domain = e.target.value;
                if (isDomain(domain)) store.edit("Set domain", (d) => setDomain(d, domain));
              }}
            >
              {DOMAINS.map((d) => (
                <option key={d.domain} value={d.domain}>
                  {d.label}
                </option>
              ))}
            </select>
          </span>
        </label>
      </Locked>
      <p className="bs-muted">Select an element or a bond to edit it. {doc.description}</p>
    </div>
  );
}

/** The side panel's editor for what is selected: an element, a bond, or else the model. */
export const Inspector = memo(function Inspector({ store }: { store: EditorStore }) {
  const selection = useEditorSelector(store, (s) => s.selection);
  if (selection.elements.length === 1 && selection.bonds.length === 0) return <ElementForm store={store} id={selection.elements[0]} />;
  if (selection.bonds.length === 1 && selection.elements.length === 0) return <BondForm store={store} id={selection.bonds[0]} />;
  if (selection.elements.length + selection.bonds.length > 1) {
    return (
      <div className="bs-inspector" data-testid="inspector">
        <h3>Selection</h3>
        <p>
          {plural(selection.elements.length, "element")}, {plural(selection.bonds.length, "bond")} selected.
        </p>
      </div>
    );
  }
  return <ModelForm store={store} />;
});
