import { memo, useState } from "react";
import { deleteObserver, deleteOutput, setObserver, setOutput } from "../core/commands";
import { formatValue, parseValue, type Value } from "../core/document";
import type { Diagnostic } from "../api/wire";
import type { EditorStore } from "../core/store";
import { Field } from "./Fields";
import { useEditorSelector } from "../hooks/useEditor";


/** Problems whose field path names an output or an observer. */
function problemsAt(diags: Diagnostic[] | undefined, prefix: string): Diagnostic[] {
  return (diags ?? []).filter((d) => d.field && d.field.replace(/^model\./, "").startsWith(prefix));
}

/**
 * Named signals of the model: observers (integrals, e.g. a joint angle as the integral of its
 * junction's flow) and outputs (expressions, e.g. a tension or a power). Both can be plotted.
 */
export const Signals = memo(function Signals({ store }: { store: EditorStore }) {
  const { observers, outputs, analysis } = useEditorSelector(store, (s) => ({ observers: s.doc.observers, outputs: s.doc.outputs, analysis: s.analysis }));
  const [kind, setKind] = useState<"output" | "observer">("output");
  const [name, setName] = useState("");
  const [expr, setExpr] = useState("");
  const diags = analysis?.diagnostics;
  return (
    <details className="bs-signals" data-testid="signals">
      <summary>
        <h3>
          Observers and outputs ({observers.length + Object.keys(outputs).length})
        </h3>
      </summary>
      {observers.map((o, i) => (
        <div key={`obs-${i}`} className="bs-signal" data-testid={`observer-${o.name}`}>
          <b>∫ {o.name}</b>
          <Field
            label="integrand"
            testid={`observer-integrand-${o.name}`}
            value={o.integrand}
            unit={o.unit}
            problems={problemsAt(diags, `observers[${i}].integrand`)}
            onCommit={(t) => store.edit("Set observer", (d) => setObserver(d, { ...o, integrand: t.trim() }, i))}
          />
          <Field
            label="initial"
            testid={`observer-initial-${o.name}`}
            value={formatValue(o.initial)}
            problems={problemsAt(diags, `observers[${i}].initial`)}
            onCommit={(t) => {
              const v = parseValue(t);
              store.edit("Set observer", (d) => setObserver(d, { ...o, initial: (v === "" || Array.isArray(v) ? 0 : v) as Value }, i));
            }}
          />
          <button type="button" className="bs-link" onClick={() => store.edit("Remove observer", (d) => deleteObserver(d, i))}>
            remove
          </button>
        </div>
      ))}
      {Object.entries(outputs).map(([n, o]) => (
        <div key={`out-${n}`} className="bs-signal" data-testid={`output-${n}`}>
          <Field
            label={n}
            testid={`output-expression-${n}`}
            value={o.expression}
            unit={o.unit}
            description={o.description}
            problems={problemsAt(diags, `outputs.${n}`)}
            onCommit={(t) => store.edit("Set output", (d) => setOutput(d, n, { ...o, expression: t.trim() }, n))}
          />
          <button type="button" className="bs-link" onClick={() => store.edit("Remove output", (d) => deleteOutput(d, n))}>
            remove
          </button>
        </div>
      ))}
      <form
        className="bs-add-signal"
        onSubmit={(e) => {
          e.preventDefault();
          const n = name.trim();
          const x = expr.trim();
          if (!n || !x) {
            store.notify(kind === "output" ? "an output needs a name and an expression" : "an observer needs a name and an integrand", "error");
            return;
          }
          const before = store.getState().doc;
          store.edit(`Add ${kind}`, (d) => (kind === "output" ? setOutput(d, n, { expression: x }) : setObserver(d, { name: n, integrand: x, initial: 0 })));
          if (store.getState().doc !== before) {
            setName("");
            setExpr("");
          }
        }}
      >
        <select data-testid="new-signal-kind" value={kind} onChange={(e) => setKind(e.target.value as "output" | "observer")}>
          <option value="output">output =</option>
          <option value="observer">observer ∫</option>
        </select>
        <input data-testid="new-signal-name" placeholder="name" value={name} onChange={(e) => setName(e.target.value)} />
        <input data-testid="new-signal-expression" placeholder={kind === "output" ? "expression, e.g. b6.e" : "integrand, e.g. j1_1.f"} value={expr} onChange={(e) => setExpr(e.target.value)} />
        <button type="submit" data-testid="add-signal">
          Add
        </button>
      </form>
    </details>
  );
});
