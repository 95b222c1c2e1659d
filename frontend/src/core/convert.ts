/**
 * Document conversion: reading a document that came from a file, the library or the server into
 * the editor's form (defaults filled in, missing positions laid out), and writing it back out.
 */

import {
  DEFAULT_SIMULATION,
  FORMAT,
  LATEST_VERSION,
  type Element,
  type ModelDocument,
  positionOf,
  type Point,
} from "./document";
import { GRID } from "./commands";
import { dictOf } from "./keys";

export class DocumentError extends Error {}

const isObject = (v: unknown): v is Record<string, unknown> => typeof v === "object" && v !== null && !Array.isArray(v);

/**
 * Migrations of documents older than the editor can show, in order: `MIGRATIONS[n]` takes
 * version n to n + 1, as the backend's list does (backend/bondstudio/model/migrations.py).
 * Versions 1 and 2 are both shown as they are (2 only adds what the editor does not draw: vector
 * bonds, matrix parameters, modules), so a document keeps its version and the server, which
 * migrates, always reads what the editor sends. Versions newer than the editor knows are refused.
 */
export const MIGRATIONS: Record<number, (doc: Record<string, unknown>) => Record<string, unknown>> = {};
const OLDEST_SHOWN = 1;

/**
 * Read a document from parsed JSON. Checks the envelope and the shape of its lists (the server
 * checks the rest), fills in defaults, and lays out elements that have no position.
 */
export function readDocument(raw: unknown): ModelDocument {
  if (!isObject(raw)) throw new DocumentError("not a model document: expected a JSON object");
  if (raw.format !== FORMAT) {
    throw new DocumentError(`not a model document: "format" must be "${FORMAT}", found ${JSON.stringify(raw.format)}`);
  }
  let data: Record<string, unknown> = raw;
  let version = typeof data.version === "number" ? data.version : NaN;
  if (!Number.isInteger(version) || version < 1) {
    throw new DocumentError(`"version" must be a whole number from 1, found ${JSON.stringify(raw.version)}`);
  }
  while (version < OLDEST_SHOWN) {
    const m = MIGRATIONS[version];
    if (!m) throw new DocumentError(`no migration from document version ${version}`);
    data = m(data);
    version += 1;
  }
  if (version > LATEST_VERSION) {
    throw new DocumentError(`document version ${version} is newer than this editor (${LATEST_VERSION}); update BondStudio`);
  }
  for (const key of ["elements", "bonds", "observers", "plots"] as const) {
    if (data[key] !== undefined && !Array.isArray(data[key])) throw new DocumentError(`"${key}" must be a list`);
  }
  for (const key of ["parameters", "outputs", "layout", "simulation"] as const) {
    if (data[key] !== undefined && !isObject(data[key])) throw new DocumentError(`"${key}" must be an object`);
  }
  const elements = (data.elements as unknown[] | undefined) ?? [];
  elements.forEach((e, i) => {
    if (!isObject(e) || typeof e.id !== "string" || typeof e.type !== "string") {
      throw new DocumentError(`elements[${i}] needs an "id" and a "type"`);
    }
  });
  const bonds = (data.bonds as unknown[] | undefined) ?? [];
  bonds.forEach((b, i) => {
    if (!isObject(b) || typeof b.id !== "string" || typeof b.from !== "string" || typeof b.to !== "string") {
      throw new DocumentError(`bonds[${i}] needs an "id", a "from" and a "to"`);
    }
  });
  const plots = (data.plots as unknown[] | undefined) ?? [];
  if (!Array.isArray(plots)) throw new DocumentError(`"plots" must be a list`);
  plots.forEach((p, i) => {
    if (!isObject(p) || typeof p.title !== "string" || !Array.isArray(p.signals) || !p.signals.every((s) => typeof s === "string")) {
      throw new DocumentError(`plots[${i}] needs a "title" and a list of signal names`);
    }
  });
  const layout = { ...((data.layout as Record<string, unknown> | undefined) ?? {}) };
  if (layout.elements !== undefined && !isObject(layout.elements)) {
    throw new DocumentError(`"layout.elements" must map element ids to positions`);
  }
  const doc: ModelDocument = {
    // Fields this editor does not edit (modules, scene, later additions) are kept as they came.
    ...(data as Partial<ModelDocument>),
    format: FORMAT,
    version: version as ModelDocument["version"],
    name: typeof data.name === "string" && data.name !== "" ? data.name : "Untitled model",
    description: typeof data.description === "string" ? data.description : "",
    parameters: (data.parameters as ModelDocument["parameters"]) ?? {},
    elements: elements as Element[],
    bonds: bonds as ModelDocument["bonds"],
    observers: (data.observers as ModelDocument["observers"]) ?? [],
    outputs: (data.outputs as ModelDocument["outputs"]) ?? {},
    simulation: { ...DEFAULT_SIMULATION, ...((data.simulation as object | undefined) ?? {}) },
    plots: (data.plots as ModelDocument["plots"]) ?? [],
    layout: { ...layout, elements: { ...((layout.elements as Record<string, Point> | undefined) ?? {}) } },
  };
  return layOutMissing(doc);
}

/** Parse a document from JSON text (an uploaded file). */
export function parseDocument(text: string): ModelDocument {
  let raw: unknown;
  try {
    raw = JSON.parse(text);
  } catch (e) {
    throw new DocumentError(`the file is not valid JSON: ${(e as Error).message}`);
  }
  return readDocument(raw);
}

/** The document as JSON text for download: the wire format, two-space indented. */
export function serializeDocument(doc: ModelDocument): string {
  return JSON.stringify(doc, null, 2) + "\n";
}

/**
 * The part of a document that the engine reads, as a string: equal keys mean the same analysis,
 * so moving an element on the canvas does not ask the server again.
 */
export function analysisKey(doc: ModelDocument): string {
  const { layout: _layout, plots: _plots, name: _name, description: _d, simulation: _s, scene: _scene, ...engine } = doc;
  // Numeric parameter values (what sliders change) do not change causality or the symbolic
  // equations; expressions might be wrong, so they count.
  const parameters = Object.fromEntries(
    Object.entries(engine.parameters).map(([k, p]) => [k, typeof p.value === "number" ? { ...p, value: 0, min: 0, max: 0 } : p]),
  );
  return JSON.stringify({ ...engine, parameters });
}

/**
 * Give every element without a position one: elements are placed in columns by their distance
 * (in bonds) from the first source, or from the first element when there is no source.
 * Elements that already have positions keep them.
 */
export function layOutMissing(doc: ModelDocument): ModelDocument {
  const positions = doc.layout.elements ?? {};
  const missing = doc.elements.filter((e) => !positionOf(doc, e.id));
  if (missing.length === 0) return doc;
  const neighbours = new Map<string, string[]>();
  for (const e of doc.elements) neighbours.set(e.id, []);
  for (const b of doc.bonds) {
    neighbours.get(b.from)?.push(b.to);
    neighbours.get(b.to)?.push(b.from);
  }
  const depth = new Map<string, number>();
  const roots = [
    ...doc.elements.filter((e) => e.type === "Se" || e.type === "Sf"),
    ...doc.elements,
  ];
  for (const root of roots) {
    if (depth.has(root.id)) continue;
    depth.set(root.id, 0);
    const queue = [root.id];
    while (queue.length) {
      const id = queue.shift()!;
      for (const n of neighbours.get(id) ?? []) {
        if (!depth.has(n)) {
          depth.set(n, depth.get(id)! + 1);
          queue.push(n);
        }
      }
    }
  }
  const placed = Object.values(positions);
  const originY = placed.length ? Math.max(...placed.map((p) => p.y)) + 6 * GRID : 0;
  const rows = new Map<number, number>();
  const next = dictOf(positions);
  for (const e of missing) {
    const col = depth.get(e.id) ?? 0;
    const row = rows.get(col) ?? 0;
    rows.set(col, row + 1);
    next[e.id] = { x: col * 8 * GRID, y: originY + row * 5 * GRID };
  }
  return { ...doc, layout: { ...doc.layout, elements: next } };
}
