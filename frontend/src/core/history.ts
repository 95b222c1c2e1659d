/**
 * Undo history as diffs of the model document.
 *
 * A document is treated as a set of records, each with a key: `element:ID`, `bond:ID`,
 * `parameter:NAME`, `output:NAME`, `position:ID` (canvas position), `field:NAME` (name,
 * description, simulation, observers, plots, modules, scene, datasets) and `layout:KEY` (other
 * editor-only data).
 * A diff maps keys to the record's value before and after, and for ordered records their index,
 * so that undoing a deletion puts the record back where it was.
 *
 * Documents are immutable: an edit makes a new document that shares every record it did not
 * touch, so a diff is found by comparing references. Only the document is in history; selection,
 * causality and results are derived and never recorded.
 */

import type { ModelDocument, Point } from "./document";

export interface RecordChange {
  before: unknown;
  after: unknown;
  beforeIndex?: number;
  afterIndex?: number;
}

export type Diff = Map<string, RecordChange>;

export interface HistoryEntry {
  label: string;
  diff: Diff;
}

type Entries = [string, unknown][];

const FIELDS = ["name", "description", "simulation", "observers", "plots", "modules", "scene", "datasets"] as const;

interface Collection {
  prefix: string;
  get(doc: ModelDocument): Entries;
  set(doc: ModelDocument, entries: Entries): ModelDocument;
  ordered: boolean;
}

const COLLECTIONS: Collection[] = [
  {
    prefix: "element",
    ordered: true,
    get: (d) => d.elements.map((e) => [e.id, e]),
    set: (d, entries) => ({ ...d, elements: entries.map(([, v]) => v) as ModelDocument["elements"] }),
  },
  {
    prefix: "bond",
    ordered: true,
    get: (d) => d.bonds.map((b) => [b.id, b]),
    set: (d, entries) => ({ ...d, bonds: entries.map(([, v]) => v) as ModelDocument["bonds"] }),
  },
  {
    prefix: "parameter",
    ordered: true,
    get: (d) => Object.entries(d.parameters),
    set: (d, entries) => ({ ...d, parameters: Object.fromEntries(entries) as ModelDocument["parameters"] }),
  },
  {
    prefix: "output",
    ordered: true,
    get: (d) => Object.entries(d.outputs),
    set: (d, entries) => ({ ...d, outputs: Object.fromEntries(entries) as ModelDocument["outputs"] }),
  },
  {
    prefix: "position",
    ordered: false,
    get: (d) => Object.entries(d.layout.elements ?? {}),
    set: (d, entries) => ({
      ...d,
      layout: { ...d.layout, elements: Object.fromEntries(entries) as Record<string, Point> },
    }),
  },
  {
    prefix: "layout",
    ordered: false,
    get: (d) => Object.entries(d.layout).filter(([k]) => k !== "elements"),
    set: (d, entries) => {
      const layout: ModelDocument["layout"] = Object.fromEntries(entries);
      if (d.layout.elements !== undefined) layout.elements = d.layout.elements;
      return { ...d, layout };
    },
  },
];

/** Structural equality of JSON values. */
export function deepEqual(a: unknown, b: unknown): boolean {
  if (a === b) return true;
  if (typeof a !== typeof b || a === null || b === null || typeof a !== "object") return false;
  if (Array.isArray(a) !== Array.isArray(b)) return false;
  if (Array.isArray(a)) {
    const bb = b as unknown[];
    return a.length === bb.length && a.every((v, i) => deepEqual(v, bb[i]));
  }
  const ao = a as Record<string, unknown>;
  const bo = b as Record<string, unknown>;
  const ak = Object.keys(ao).filter((k) => ao[k] !== undefined);
  const bk = Object.keys(bo).filter((k) => bo[k] !== undefined);
  return ak.length === bk.length && ak.every((k) => deepEqual(ao[k], bo[k]));
}

/** The records that differ between two documents. */
export function diffDocuments(a: ModelDocument, b: ModelDocument): Diff {
  const diff: Diff = new Map();
  for (const f of FIELDS) {
    if (a[f] !== b[f] && !deepEqual(a[f], b[f])) diff.set(`field:${f}`, { before: a[f], after: b[f] });
  }
  for (const c of COLLECTIONS) {
    const before = c.get(a);
    const after = c.get(b);
    const bi = new Map(before.map(([k, v], i) => [k, { v, i }]));
    const ai = new Map(after.map(([k, v], i) => [k, { v, i }]));
    for (const [k, { v, i }] of bi) {
      const other = ai.get(k);
      if (!other) {
        diff.set(`${c.prefix}:${k}`, { before: v, after: undefined, beforeIndex: c.ordered ? i : undefined });
      } else if (other.v !== v && !deepEqual(other.v, v)) {
        diff.set(`${c.prefix}:${k}`, { before: v, after: other.v });
      }
    }
    for (const [k, { v, i }] of ai) {
      if (!bi.has(k)) {
        diff.set(`${c.prefix}:${k}`, { before: undefined, after: v, afterIndex: c.ordered ? i : undefined });
      }
    }
  }
  return diff;
}

/** Apply a diff forwards (`redo`, sets the `after` values) or backwards (`undo`). */
export function applyDiff(doc: ModelDocument, diff: Diff, direction: "redo" | "undo"): ModelDocument {
  const forward = direction === "redo";
  let out = doc;
  for (const f of FIELDS) {
    const ch = diff.get(`field:${f}`);
    if (ch) {
      const v = forward ? ch.after : ch.before;
      out = { ...out, [f]: v };
      if (v === undefined) delete (out as unknown as Record<string, unknown>)[f];
    }
  }
  for (const c of COLLECTIONS) {
    const changes: [string, RecordChange][] = [];
    const prefix = `${c.prefix}:`;
    for (const [key, ch] of diff) if (key.startsWith(prefix)) changes.push([key.slice(prefix.length), ch]);
    if (changes.length === 0) continue;
    const target = new Map<string, { value: unknown; index?: number }>();
    for (const [k, ch] of changes) {
      target.set(k, forward ? { value: ch.after, index: ch.afterIndex } : { value: ch.before, index: ch.beforeIndex });
    }
    const entries: Entries = [];
    const present = new Set<string>();
    for (const [k, v] of c.get(out)) {
      present.add(k);
      const t = target.get(k);
      if (!t) entries.push([k, v]);
      else if (t.value !== undefined) entries.push([k, t.value]);
    }
    const inserts = [...target.entries()]
      .filter(([k, t]) => t.value !== undefined && !present.has(k))
      .sort((x, y) => (x[1].index ?? Infinity) - (y[1].index ?? Infinity));
    for (const [k, t] of inserts) {
      const at = t.index === undefined ? entries.length : Math.min(t.index, entries.length);
      entries.splice(at, 0, [k, t.value]);
    }
    out = c.set(out, entries);
  }
  return out;
}

/** One diff that does what `first` then `second` do; no-op records are dropped. */
export function squashDiffs(first: Diff, second: Diff): Diff {
  const out: Diff = new Map(first);
  for (const [k, ch] of second) {
    const prev = out.get(k);
    if (!prev) {
      out.set(k, ch);
      continue;
    }
    const merged: RecordChange = {
      before: prev.before,
      beforeIndex: prev.beforeIndex,
      after: ch.after,
      afterIndex: ch.afterIndex,
    };
    if (deepEqual(merged.before, merged.after) && merged.before !== undefined) {
      out.delete(k);
    } else if (merged.before === undefined && merged.after === undefined) {
      out.delete(k);
    } else {
      out.set(k, merged);
    }
  }
  return out;
}

/**
 * Undo and redo stacks of diffs. An entry that is still open (a gesture in progress: a drag, a
 * slider pull) takes in every further change until it is closed, so one gesture is one step.
 */
export class History {
  private undos: HistoryEntry[] = [];
  private redos: HistoryEntry[] = [];
  private open = false;

  constructor(private readonly limit = 500) {}

  /** Record a change. `squash` merges it into the open entry (same gesture) when there is one. */
  record(label: string, diff: Diff, squash = false): void {
    if (diff.size === 0) return;
    const last = this.undos[this.undos.length - 1];
    if (squash && this.open && last) {
      last.diff = squashDiffs(last.diff, diff);
      if (last.diff.size === 0) this.undos.pop();
    } else {
      this.undos.push({ label, diff });
      if (this.undos.length > this.limit) this.undos.shift();
    }
    this.open = squash;
    this.redos = [];
  }

  /** Close the open entry: the next change starts a new undo step. */
  close(): void {
    this.open = false;
  }

  get canUndo(): boolean {
    return this.undos.length > 0;
  }

  get canRedo(): boolean {
    return this.redos.length > 0;
  }

  /** Label of the step that undo would take back. */
  get undoLabel(): string | undefined {
    return this.undos[this.undos.length - 1]?.label;
  }

  get redoLabel(): string | undefined {
    return this.redos[this.redos.length - 1]?.label;
  }

  get size(): number {
    return this.undos.length;
  }

  undo(doc: ModelDocument): ModelDocument {
    this.open = false;
    const entry = this.undos.pop();
    if (!entry) return doc;
    this.redos.push(entry);
    return applyDiff(doc, entry.diff, "undo");
  }

  redo(doc: ModelDocument): ModelDocument {
    this.open = false;
    const entry = this.redos.pop();
    if (!entry) return doc;
    this.undos.push(entry);
    return applyDiff(doc, entry.diff, "redo");
  }

  clear(): void {
    this.undos = [];
    this.redos = [];
    this.open = false;
  }
}
