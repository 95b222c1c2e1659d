/**
 * Edits of the model document as pure functions: each takes a document and returns a new one,
 * sharing every record it did not change (so that history can diff by reference).
 *
 * A command that cannot be carried out throws a CommandError whose message says what is wrong
 * and what to do, naming the element or bond.
 */

import {
  bondsOf,
  findBond,
  positionOf,
  findElement,
  isIdentifier,
  type Bond,
  type Element,
  type ModelDocument,
  type Observer,
  type Output,
  type Parameter,
  type ParameterValue,
  type Point,
  type Value,
  LATEST_VERSION,
} from "./document";
import type { Domain } from "./domains";
import { CommandError } from "./errors";
import { dict, dictOf, hasOwn, own } from "./keys";
import { defaultParameters, isModuleType, isTwoPort, type Library } from "./library";
import { isModule, pickModulePort } from "./modules";

export { CommandError };

export const GRID = 20;

/** Snap a point to the canvas grid. */
export function snap(p: Point, grid = GRID): Point {
  return { x: Math.round(p.x / grid) * grid, y: Math.round(p.y / grid) * grid };
}

/** A prefix for new ids of a type: junctions get `j0_`/`j1_`, others their type name. */
export function idPrefix(type: string): string {
  if (type === "0") return "j0_";
  if (type === "1") return "j1_";
  return isIdentifier(type) ? type : "e";
}

/** The first `prefix` + n (n = 1, 2, ...) not yet used by an element, a bond or a parameter. */
export function freshId(doc: ModelDocument, prefix: string, taken: Set<string> = new Set()): string {
  const used = new Set<string>([
    ...doc.elements.map((e) => e.id),
    ...doc.bonds.map((b) => b.id),
    ...Object.keys(doc.parameters),
    ...taken,
  ]);
  for (let n = 1; ; n++) {
    const id = `${prefix}${n}`;
    if (!used.has(id)) return id;
  }
}

function withPositions(doc: ModelDocument, positions: Record<string, Point>): ModelDocument {
  return { ...doc, layout: { ...doc.layout, elements: { ...(doc.layout.elements ?? {}), ...positions } } };
}

/** The document as version 2 when it uses what version 2 adds (modules, vector bonds). */
function asVersion2(doc: ModelDocument): ModelDocument {
  return doc.version >= LATEST_VERSION ? doc : { ...doc, version: LATEST_VERSION };
}

/**
 * Add an element of a library type at a canvas position; returns the document and the new id.
 * It starts with the type's default parameters and, for a RigidBody, its default points.
 */
export function addElement(
  doc: ModelDocument,
  library: Library,
  type: string,
  at: Point,
  id?: string,
): { doc: ModelDocument; id: string } {
  const spec = own(library, type);
  if (!spec) throw new CommandError(`unknown element type ${JSON.stringify(type)}; pick one from the palette`);
  const newId = id ?? freshId(doc, idPrefix(type));
  if (findElement(doc, newId)) throw new CommandError(`element ${newId} exists already; choose another id`);
  const element: Element = { id: newId, type };
  const params = defaultParameters(spec);
  if (Object.keys(params).length > 0) element.parameters = params;
  if (spec.points) element.points = Object.fromEntries(Object.entries(spec.points.default).map(([k, v]) => [k, [...v]]));
  let next: ModelDocument = { ...doc, elements: [...doc.elements, element] };
  if (isModuleType(spec)) next = asVersion2(next);
  return { doc: withPositions(next, { [newId]: snap(at) }), id: newId };
}

/** Number of bonds a type allows (junctions and modules: any). */
function maxBonds(library: Library, type: string): number {
  const spec = own(library, type);
  if (!spec) return Infinity;
  if (spec.max_bonds === null || spec.max_bonds === undefined) return spec.category === "junction" || spec.category === "module" ? Infinity : 1;
  return spec.max_bonds;
}

/**
 * The port a new bond takes on a two-port. Power goes in at `p1` and out at `p2`, so a bond
 * leaving the element takes `p2` when it is free, a bond coming in takes `p1`; otherwise the other.
 */
export function pickPort(doc: ModelDocument, elementId: string, end: "from" | "to"): string | undefined {
  const used = new Set<string>();
  for (const b of bondsOf(doc, elementId)) {
    if (b.from === elementId && b.from_port) used.add(b.from_port);
    if (b.to === elementId && b.to_port) used.add(b.to_port);
  }
  const preferred = end === "from" ? ["p2", "p1"] : ["p1", "p2"];
  return preferred.find((p) => !used.has(p));
}

/** The ports a drawing gesture named at each end (a module's port marker), if any. */
export interface BondEnds {
  fromPort?: string | null;
  toPort?: string | null;
}

/**
 * Add a bond from one element to another (power direction `from` -> `to`). At a module it takes
 * the port the gesture named, else the module's first free port (of the dimension of the port
 * at the other end, when that is a module too), and the bond takes that port's dimension.
 */
export function addBond(
  doc: ModelDocument,
  library: Library,
  from: string,
  to: string,
  id?: string,
  ends: BondEnds = {},
): { doc: ModelDocument; id: string } {
  if (from === to) throw new CommandError(`a bond needs two elements; ${from} cannot be bonded to itself`);
  const a = findElement(doc, from);
  const b = findElement(doc, to);
  if (!a) throw new CommandError(`no element ${from}`);
  if (!b) throw new CommandError(`no element ${to}`);
  for (const el of [a, b]) {
    const count = bondsOf(doc, el.id).length;
    const max = maxBonds(library, el.type);
    if (count >= max) {
      throw new CommandError(
        `${el.id} (${el.type}) takes ${max === 1 ? "one bond" : `${max} bonds`} and has ${count}; delete a bond first`,
      );
    }
  }
  const bond: Bond = { id: id ?? freshId(doc, "b"), from, to };
  const aModule = isModule(a, library);
  const bModule = isModule(b, library);
  let dimension: number | undefined;
  // A named port decides the dimension; the other module end then takes a port of that dimension.
  const order: ("from" | "to")[] = !ends.fromPort && ends.toPort ? ["to", "from"] : ["from", "to"];
  for (const end of order) {
    const [el, isMod, port] = end === "from" ? [a, aModule, ends.fromPort] : [b, bModule, ends.toPort];
    if (!isMod) continue;
    const picked = pickModulePort(doc, library, el.id, { port, dimension });
    dimension = picked.dimension;
    if (end === "from") bond.from_port = picked.name;
    else bond.to_port = picked.name;
  }
  if (!aModule && isTwoPort(own(library, a.type))) bond.from_port = pickPort(doc, from, "from");
  if (!bModule && isTwoPort(own(library, b.type))) bond.to_port = pickPort(doc, to, "to");
  if (dimension !== undefined && dimension > 1) bond.dimension = dimension;
  const next = { ...doc, bonds: [...doc.bonds, bond] };
  return { doc: dimension !== undefined && dimension > 1 ? asVersion2(next) : next, id: bond.id };
}

/** Reverse the power direction of bonds: swap their ends and ports. */
export function reverseBonds(doc: ModelDocument, ids: string[]): ModelDocument {
  const set = new Set(ids);
  if (set.size === 0) return doc;
  return {
    ...doc,
    bonds: doc.bonds.map((b) => {
      if (!set.has(b.id)) return b;
      const r: Bond = { id: b.id, from: b.to, to: b.from };
      if (b.to_port) r.from_port = b.to_port;
      if (b.from_port) r.to_port = b.from_port;
      if (b.dimension !== undefined) r.dimension = b.dimension; // a vector bond stays one
      return r;
    }),
  };
}

/**
 * Swap the ports `p1` and `p2` of a two-port on every bond attached to it (the law's sense:
 * `p1` is where the modulus divides the effort, see the element library).
 */
export function swapPorts(doc: ModelDocument, elementId: string): ModelDocument {
  const other = (p: string | null | undefined) => (p === "p1" ? "p2" : p === "p2" ? "p1" : p);
  let changed = false;
  const bonds = doc.bonds.map((b) => {
    if (b.from !== elementId && b.to !== elementId) return b;
    changed = true;
    const r: Bond = { ...b };
    if (b.from === elementId && b.from_port) r.from_port = other(b.from_port);
    if (b.to === elementId && b.to_port) r.to_port = other(b.to_port);
    return r;
  });
  return changed ? { ...doc, bonds } : doc;
}

/** Delete elements (with their bonds and positions) and bonds. */
export function deleteItems(doc: ModelDocument, elementIds: string[], bondIds: string[]): ModelDocument {
  const els = new Set(elementIds);
  const bonds = new Set(bondIds);
  if (els.size === 0 && bonds.size === 0) return doc;
  const positions = { ...(doc.layout.elements ?? {}) };
  for (const id of els) delete positions[id];
  return {
    ...doc,
    elements: doc.elements.filter((e) => !els.has(e.id)),
    bonds: doc.bonds.filter((b) => !bonds.has(b.id) && !els.has(b.from) && !els.has(b.to)),
    layout: { ...doc.layout, elements: positions },
  };
}

/** Move elements to new canvas positions (snapped to the grid unless `grid` is 0). */
export function moveElements(doc: ModelDocument, positions: Record<string, Point>, grid = GRID): ModelDocument {
  const changed = dict<Point>();
  for (const [id, p] of Object.entries(positions)) {
    if (!findElement(doc, id)) continue;
    const q = grid > 0 ? snap(p, grid) : p;
    const old = positionOf(doc, id);
    if (!old || old.x !== q.x || old.y !== q.y) changed[id] = q;
  }
  return Object.keys(changed).length ? withPositions(doc, changed) : doc;
}

function updateElement(doc: ModelDocument, id: string, f: (e: Element) => Element): ModelDocument {
  if (!findElement(doc, id)) throw new CommandError(`no element ${id}`);
  return { ...doc, elements: doc.elements.map((e) => (e.id === id ? f(e) : e)) };
}

/**
 * Set one of an element's parameters or laws. An empty string removes it. For alternatives
 * (parameters sharing a `choice`, e.g. a C's compliance, stiffness or effort law), setting one
 * removes the others.
 */
export function setElementParameter(
  doc: ModelDocument,
  library: Library,
  id: string,
  name: string,
  value: ParameterValue | "",
): ModelDocument {
  return updateElement(doc, id, (e) => {
    const spec = own(library, e.type)?.parameters.find((p) => p.name === name);
    const params = { ...(e.parameters ?? {}) };
    if (value === "") delete params[name];
    else {
      if (spec?.choice) {
        for (const other of own(library, e.type)!.parameters) {
          if (other.choice === spec.choice && other.name !== name) delete params[other.name];
        }
      }
      params[name] = value;
    }
    const out: Element = { ...e, parameters: params };
    if (Object.keys(params).length === 0) delete out.parameters;
    return out;
  });
}

/** Set an element's label (the text after its type, `JA` in `I: JA`); empty removes it. */
export function setElementLabel(doc: ModelDocument, id: string, label: string): ModelDocument {
  return updateElement(doc, id, (e) => {
    const out: Element = { ...e };
    if (label.trim() === "") delete out.label;
    else out.label = label;
    return out;
  });
}

/** Set a storage element's initial state; empty removes it. */
export function setElementInitial(doc: ModelDocument, id: string, initial: Value | Value[] | ""): ModelDocument {
  return updateElement(doc, id, (e) => {
    const out: Element = { ...e };
    if (initial === "") delete out.initial;
    else out.initial = initial;
    return out;
  });
}

/** Rename an element: its bonds and position follow. Expressions that name it are not rewritten. */
export function renameElement(doc: ModelDocument, id: string, newId: string): ModelDocument {
  if (id === newId) return doc;
  if (!isIdentifier(newId)) {
    throw new CommandError(`${JSON.stringify(newId)} is not a usable id: start with a letter or _, then letters, digits or _`);
  }
  if (findElement(doc, newId) || findBond(doc, newId) || hasOwn(doc.parameters, newId)) {
    throw new CommandError(`the name ${newId} is taken; choose another`);
  }
  const next = updateElement(doc, id, (e) => ({ ...e, id: newId }));
  const positions = dictOf(doc.layout.elements);
  const at = own(positions, id);
  if (at) {
    positions[newId] = at;
    delete positions[id];
  }
  return {
    ...next,
    bonds: next.bonds.map((b) =>
      b.from === id || b.to === id ? { ...b, from: b.from === id ? newId : b.from, to: b.to === id ? newId : b.to } : b,
    ),
    layout: { ...next.layout, elements: positions },
  };
}

/** Set a model parameter (merge of the given fields); creates it when missing. */
export function setModelParameter(doc: ModelDocument, name: string, patch: Partial<Parameter>): ModelDocument {
  if (!isIdentifier(name)) throw new CommandError(`${JSON.stringify(name)} is not a usable parameter name`);
  const old = own(doc.parameters, name) ?? { value: 0 };
  return { ...doc, parameters: { ...doc.parameters, [name]: { ...old, ...patch } } };
}

/** Remove a model parameter. */
export function deleteModelParameter(doc: ModelDocument, name: string): ModelDocument {
  if (!hasOwn(doc.parameters, name)) return doc;
  const parameters = { ...doc.parameters };
  delete parameters[name];
  return { ...doc, parameters };
}

/** What copy puts on the clipboard: elements, the bonds between them, their positions. */
export interface Clipboard {
  kind: "bondstudio-clipboard";
  elements: Element[];
  bonds: Bond[];
  positions: Record<string, Point>;
}

/** The selected elements and the bonds that join two of them, ready to paste. */
export function copyItems(doc: ModelDocument, elementIds: string[]): Clipboard {
  const set = new Set(elementIds);
  const positions = dict<Point>();
  for (const id of set) {
    const p = positionOf(doc, id);
    if (p) positions[id] = p;
  }
  return {
    kind: "bondstudio-clipboard",
    elements: doc.elements.filter((e) => set.has(e.id)),
    bonds: doc.bonds.filter((b) => set.has(b.from) && set.has(b.to)),
    positions,
  };
}

/**
 * Paste a clipboard: every element and bond gets a fresh id (labels are kept), positions are
 * shifted by `offset`. Returns the new ids so that the editor can select them.
 */
export function pasteItems(
  doc: ModelDocument,
  clip: Clipboard,
  offset: Point = { x: 2 * GRID, y: 2 * GRID },
): { doc: ModelDocument; elements: string[]; bonds: string[] } {
  const rename = new Map<string, string>();
  const taken = new Set<string>();
  const elements: Element[] = clip.elements.map((e) => {
    const id = freshId(doc, idPrefix(e.type), taken);
    taken.add(id);
    rename.set(e.id, id);
    return { ...e, id };
  });
  const bonds: Bond[] = clip.bonds.map((b) => {
    const id = freshId(doc, "b", taken);
    taken.add(id);
    return { ...b, id, from: rename.get(b.from)!, to: rename.get(b.to)! };
  });
  const positions: Record<string, Point> = {};
  clip.elements.forEach((e, i) => {
    const p = own(clip.positions, e.id) ?? { x: i * 3 * GRID, y: 0 };
    positions[rename.get(e.id)!] = snap({ x: p.x + offset.x, y: p.y + offset.y });
  });
  const next = withPositions({ ...doc, elements: [...doc.elements, ...elements], bonds: [...doc.bonds, ...bonds] }, positions);
  return { doc: next, elements: elements.map((e) => e.id), bonds: bonds.map((b) => b.id) };
}

/** Rename the model. */
export function setName(doc: ModelDocument, name: string): ModelDocument {
  return name === doc.name ? doc : { ...doc, name };
}

/** Choose the document's physical domain: the units its efforts, flows and parameters are shown in. */
export function setDomain(doc: ModelDocument, domain: Domain): ModelDocument {
  return doc.domain === domain ? doc : { ...doc, domain };
}

/** Replace the default plots. */
export function setPlots(doc: ModelDocument, plots: ModelDocument["plots"]): ModelDocument {
  return { ...doc, plots };
}

/** Add or change a named output (an expression evaluated on the result); renaming moves it. */
export function setOutput(doc: ModelDocument, name: string, output: Output, oldName?: string): ModelDocument {
  if (!isIdentifier(name)) throw new CommandError(`${JSON.stringify(name)} is not a usable output name`);
  if (name !== oldName && (hasOwn(doc.outputs, name) || doc.observers.some((o) => o.name === name))) {
    throw new CommandError(`the name ${name} is taken by another output or observer`);
  }
  const entries = Object.entries(doc.outputs);
  const at = oldName !== undefined ? entries.findIndex(([k]) => k === oldName) : -1;
  if (at >= 0) entries[at] = [name, output];
  else entries.push([name, output]);
  return { ...doc, outputs: Object.fromEntries(entries) };
}

export function deleteOutput(doc: ModelDocument, name: string): ModelDocument {
  if (!hasOwn(doc.outputs, name)) return doc;
  const outputs = { ...doc.outputs };
  delete outputs[name];
  return { ...doc, outputs };
}

/** Add or change an observer (a named integral); `index` says which one to change. */
export function setObserver(doc: ModelDocument, observer: Observer, index?: number): ModelDocument {
  if (!isIdentifier(observer.name)) throw new CommandError(`${JSON.stringify(observer.name)} is not a usable observer name`);
  const clash = doc.observers.some((o, i) => o.name === observer.name && i !== index) || hasOwn(doc.outputs, observer.name);
  if (clash) throw new CommandError(`the name ${observer.name} is taken by another output or observer`);
  const observers = [...doc.observers];
  if (index !== undefined && index >= 0 && index < observers.length) observers[index] = observer;
  else observers.push(observer);
  return { ...doc, observers };
}

export function deleteObserver(doc: ModelDocument, index: number): ModelDocument {
  if (index < 0 || index >= doc.observers.length) return doc;
  return { ...doc, observers: doc.observers.filter((_, i) => i !== index) };
}
