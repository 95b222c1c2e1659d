import { memo, useState } from "react";
import { CommandError, deleteModelParameter, setModelParameter } from "../core/commands";
import { formatValue, isIdentifier, parseValue, type Parameter } from "../core/document";
import { hasOwn } from "../core/keys";
import type { EditorStore } from "../core/store";
import { parameterProblems } from "../core/problems";
import { valueWithUnit } from "../core/units";
import { Field } from "./Fields";
import { useEditorSelector } from "../hooks/useEditor";
import { isLogSlider, SLIDER_STEPS, sliderPosition, sliderValue } from "../core/tuning";

/** A number as a slider's readout: 4 significant digits. */
export function readout(v: number): string {
  if (v === 0) return "0";
  const a = Math.abs(v);
  return a >= 1e-3 && a < 1e5 ? String(Number(v.toPrecision(4))) : v.toExponential(3);
}

/** Whether a parameter gets a slider: a number with a range (`min` < `max`). */
export function hasSlider(p: Parameter): p is Parameter & { value: number; min: number; max: number } {
  return typeof p.value === "number" && typeof p.min === "number" && typeof p.max === "number" && p.max > p.min;
}

/**
 * A parameter's slider (log scale over more than two decades, core/tuning.ts): pulling it changes the document (one pull, one undo step; tuning, so a
 * read-only shared model takes it too) and re-simulates while it moves (`onTune`).
 */
export function ParameterSlider({ store, name, parameter: p, onTune }: { store: EditorStore; name: string; parameter: Parameter & { value: number; min: number; max: number }; onTune: () => void }) {
  const end = () => {
    if (store.inGesture) store.endGesture();
  };
  return (
    <div className="bs-slider">
      <input
        type="range"
        data-testid={`slider-${name}`}
        aria-label={`${name} slider`}
        min={0}
        max={SLIDER_STEPS}
        step={1}
        value={Math.round(sliderPosition(p.value, p.min, p.max))}
        data-scale={isLogSlider(p.min, p.max) ? "log" : "linear"}
        aria-valuetext={readout(p.value)}
        onPointerDown={() => store.beginGesture(`Set ${name}`)}
        onPointerUp={end}
        onKeyUp={end}
        onBlur={end}
        onChange={(e) => {
          // Positions, not values: the value moves only when the thumb leaves the step it is shown
          // at (a touch that lands on the thumb's own, rounded, position moves nothing).
          const at = Number(e.target.value);
          if (at === Math.round(sliderPosition(p.value, p.min, p.max))) return; // the thumb's own step: no move
          const v = sliderValue(at, p.min, p.max);
          store.apply(`Set ${name}`, (d) => setModelParameter(d, name, { value: v }));
          onTune();
        }}
      />
      <span className="bs-slider-range">
        {readout(p.min)} … {readout(p.max)}
      </span>
    </div>
  );
}

/**
 * The model's parameters, each with its value field and, with a min and max, its slider. A
 * read-only shared model shows no way to add or remove one (only tuning is allowed).
 */
export const Parameters = memo(function Parameters({ store, onTune }: { store: EditorStore; onTune: () => void }) {
  const { parameters, analysis, readOnly } = useEditorSelector(store, (s) => ({ parameters: s.doc.parameters, analysis: s.analysis, readOnly: !!s.readOnly }));
  const doc = { parameters };
  const [newName, setNewName] = useState("");
  const entries = Object.entries(doc.parameters);
  return (
    <section className="bs-parameters" data-testid="parameters">
      <h3>Parameters</h3>
      {entries.length === 0 && <p className="bs-muted">No model parameters. Elements may name parameters in their values.</p>}
      {entries.map(([name, p]) => (
        <div key={name} className="bs-parameter" data-testid={`parameter-${name}`}>
          <Field
            label={name}
            testid={`parameter-value-${name}`}
            value={formatValue(p.value)}
            unit={p.unit}
            description={p.description}
            problems={parameterProblems(analysis?.diagnostics, name)}
            onCommit={(t) => {
              // "10 mm" in a parameter in m is 0.01; a unit of another dimension is refused here,
              // one this side does not know is left to the server (it converts it, or names it)
              const typed = valueWithUnit(t, p.unit);
              if (typed.kind === "wrong") {
                store.notify(`parameter ${name}: ${typed.message}`, "error");
                return;
              }
              const v = typed.kind === "value" ? typed.value : parseValue(t);
              if (v === "" || Array.isArray(v)) {
                if (Array.isArray(v)) store.notify(`parameter ${name}: a model parameter is a number or an expression`, "error");
                return;
              }
              store.apply(`Set ${name}`, (d) => setModelParameter(d, name, { value: v }));
              onTune();
            }}
          />
          {hasSlider(p) && <ParameterSlider store={store} name={name} parameter={p} onTune={onTune} />}
          {!readOnly && (
            <button
              type="button"
              className="bs-link"
              title={`Remove parameter ${name}`}
              onClick={() => store.apply(`Remove ${name}`, (d) => deleteModelParameter(d, name))}
            >
              remove
            </button>
          )}
        </div>
      ))}
      {!readOnly && (
        <form
          className="bs-add-parameter"
          onSubmit={(e) => {
            e.preventDefault();
            const name = newName.trim();
            if (!isIdentifier(name)) {
              store.notify(`"${name}" is not a usable parameter name: a letter or _, then letters, digits or _`, "error");
              return;
            }
            if (hasOwn(doc.parameters, name)) {
              store.notify(`parameter ${name} exists already`, "error");
              return;
            }
            try {
              store.apply(`Add ${name}`, (d) => setModelParameter(d, name, { value: 1 }));
              setNewName("");
            } catch (err) {
              if (err instanceof CommandError) store.notify(err.message, "error");
            }
          }}
        >
          <input data-testid="new-parameter-name" placeholder="new parameter name" value={newName} onChange={(e) => setNewName(e.target.value)} />
          <button type="submit">Add</button>
        </form>
      )}
    </section>
  );
});

/**
 * The sliders alone, compact: presenter mode's strip under the plots, where a teacher tunes the
 * model live. Each with its name, value and unit; only the parameters that have a range.
 */
export const ParameterSliders = memo(function ParameterSliders({ store, onTune }: { store: EditorStore; onTune: () => void }) {
  const parameters = useEditorSelector(store, (s) => s.doc.parameters);
  const sliders = Object.entries(parameters).filter((e): e is [string, Parameter & { value: number; min: number; max: number }] => hasSlider(e[1]));
  if (sliders.length === 0) return null;
  return (
    <div className="bs-parameter-sliders" data-testid="parameter-sliders" role="group" aria-label="Parameter sliders">
      {sliders.map(([name, p]) => (
        <div key={name} className="bs-parameter-slider" data-testid={`parameter-slider-${name}`} title={p.description}>
          <span className="bs-parameter-slider-name">{name}</span>
          <ParameterSlider store={store} name={name} parameter={p} onTune={onTune} />
          <output className="bs-parameter-slider-value" data-testid={`slider-value-${name}`}>
            {readout(p.value)}
            {p.unit && p.unit !== "-" ? <span className="bs-unit"> {p.unit}</span> : null}
          </output>
        </div>
      ))}
    </div>
  );
});
