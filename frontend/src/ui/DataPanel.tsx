import { memo, useMemo, useState } from "react";
import { ApiError } from "../api/client";
import { fitsApi } from "../api/fits";
import { datasetsOf, datasetSummary, defaultTimeColumn, deleteDataset, formProblem, headerColumns, nameFromFile, parseRequest, setDataset, type DatasetForm } from "../core/datasets";
import type { EditorStore } from "../core/store";
import { useEditorSelector } from "../hooks/useEditor";
import "./fitting.css";

const EMPTY_FORM: DatasetForm = { csv: "", name: "data", time: "", units: new Map(), source: "", interpolation: "linear", outside: "hold" };

/**
 * The Data tab: measured data for the model (issue #16). A CSV is uploaded or pasted, its time
 * column and units chosen, and the server reads it (`POST /api/datasets/parse`: a bad cell is a
 * message naming its row and column, shown beside the input); "Add to model" is one undoable
 * edit of `datasets[NAME]`. The list shows the model's data sets with Remove. A column is then a
 * signal the plots can show (`NAME.COLUMN`, under "Measured") and laws can read.
 *
 * Every name, header, unit and source here is the file's text: it reaches the page as text
 * nodes and attribute values only.
 */
export const DataPanel = memo(function DataPanel({ store }: { store: EditorStore }) {
  const datasets = useEditorSelector(store, (s) => s.doc.datasets);
  const list = useMemo(() => [...datasetsOf({ datasets })], [datasets]);
  const [form, setForm] = useState<DatasetForm>(EMPTY_FORM);
  const [error, setError] = useState<string | null>(null);
  const [busy, setBusy] = useState(false);
  const columns = useMemo(() => headerColumns(form.csv), [form.csv]);
  const time = form.time || defaultTimeColumn(columns);
  const problem = formProblem(form);

  const setText = (csv: string, source = form.source, name = form.name) => {
    setError(null);
    setForm({ ...form, csv, source, name, time: "", units: new Map() });
  };
  const onFile = async (file: File | undefined) => {
    if (!file) return;
    const text = await file.text();
    setText(text, file.name, nameFromFile(file.name));
  };
  const add = async () => {
    setError(null);
    setBusy(true);
    try {
      const body = parseRequest({ ...form, time });
      const dataset = await fitsApi.parseDataset(body);
      if (store.edit(`Add data set ${body.name}`, (d) => setDataset(d, body.name, dataset))) {
        store.notify(`Data set ${body.name}: ${datasetSummary(dataset)}`);
      }
    } catch (e) {
      setError(e instanceof ApiError ? e.message : `could not read the file: ${(e as Error).message}`);
    } finally {
      setBusy(false);
    }
  };

  return (
    <section className="bs-data" data-testid="data-panel">
      <div className="bs-data-form">
        <fieldset>
          <legend>Measured data (CSV)</legend>
          <label className="bs-data-file">
            file <input type="file" accept=".csv,.tsv,.txt,text/csv,text/plain" data-testid="data-file" onChange={(e) => void onFile(e.target.files?.[0])} />
          </label>
          <textarea
            data-testid="data-text"
            rows={4}
            spellCheck={false}
            placeholder={"or paste it: a header, then one row per sample\ntime [s], x [m]\n0, 0\n0.1, 0.002"}
            value={form.csv}
            onChange={(e) => setText(e.target.value)}
          />
          {error && (
            <p className="bs-error" role="alert" data-testid="data-error">
              {error}
            </p>
          )}
        </fieldset>
        <fieldset>
          <legend>As</legend>
          <label>
            name <input data-testid="data-name" value={form.name} maxLength={64} onChange={(e) => setForm({ ...form, name: e.target.value })} />
          </label>
          <label>
            time{" "}
            <select data-testid="data-time" value={time} onChange={(e) => setForm({ ...form, time: e.target.value })}>
              {columns.map((c, i) => (
                <option key={i} value={c.name}>
                  {c.unit ? `${c.name} [${c.unit}]` : c.name}
                </option>
              ))}
            </select>
          </label>
          <label title="Between samples, as laws read a column">
            between{" "}
            <select data-testid="data-interpolation" value={form.interpolation} onChange={(e) => setForm({ ...form, interpolation: e.target.value as DatasetForm["interpolation"] })}>
              <option value="linear">linear</option>
              <option value="hold">hold</option>
            </select>
          </label>
          <label title="Outside the measured span">
            outside{" "}
            <select data-testid="data-outside" value={form.outside} onChange={(e) => setForm({ ...form, outside: e.target.value as DatasetForm["outside"] })}>
              <option value="hold">hold the ends</option>
              <option value="zero">zero</option>
              <option value="refuse">refuse a run</option>
            </select>
          </label>
          <button type="button" className="bs-primary" data-testid="data-add" disabled={busy || problem !== null} title={problem ?? "Read the file on the server and add it to the model (undoable)"} onClick={() => void add()}>
            Add to model
          </button>
          {problem && form.csv && <span className="bs-muted" data-testid="data-problem">{problem}</span>}
        </fieldset>
        {columns.length > 1 && (
          <fieldset data-testid="data-units">
            <legend>Units (blank: the header's; a time in ms is converted)</legend>
            {columns.map((c, i) => (
              <label key={i} className="bs-data-unit">
                {c.name}{" "}
                <input
                  data-testid={`data-unit-${i}`}
                  placeholder={c.unit || "unit"}
                  value={form.units.get(c.name) ?? ""}
                  onChange={(e) => setForm({ ...form, units: new Map([...form.units, [c.name, e.target.value]]) })}
                />
              </label>
            ))}
          </fieldset>
        )}
      </div>
      <table className="bs-data-list" data-testid="data-list">
        <caption className="bs-muted">{list.length === 0 ? "The model has no measured data yet." : "The model's data sets: plot a column as NAME.COLUMN (the plots' Signals, under Measured)"}</caption>
        <tbody>
          {list.map(([name, d]) => (
            <tr key={name} data-testid="dataset-row" data-name={name} data-rows={d.time.length}>
              <th scope="row">{name}</th>
              <td>{datasetSummary(d)}</td>
              <td className="bs-muted">{d.source}</td>
              <td>
                <button type="button" className="bs-link" data-testid={`dataset-remove-${name}`} onClick={() => store.edit(`Remove data set ${name}`, (doc) => deleteDataset(doc, name))}>
                  remove
                </button>
              </td>
            </tr>
          ))}
        </tbody>
      </table>
    </section>
  );
});
