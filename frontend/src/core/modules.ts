/**
 * Modules in the editor: which elements are modules, their ports (with dimensions), which port a
 * new bond takes, and the edits of a RigidBody's points (each point is a port).
 *
 * A module is an element of a module type of the library (category `module`: RigidBody,
 * CompliantJoint; its ports come from the library and, for a RigidBody, from its `points`) or of
 * type `module`, naming a submodel of the document's `modules` (its ports come from there).
 * No React here.
 */

import { bondsOf, findElement, isIdentifier, type Bond, type Element, type ModelDocument, type Value } from "./document";
import { CommandError } from "./errors";
import { hasOwn, own } from "./keys";
import { isModuleType, type Library } from "./library";

export interface ModulePort {
  name: string;
  /** Dimension of the bonds the port takes (3 for the ports of a rigid body). */
  dimension: number;
  description: string;
  /** A RigidBody's port made by one of its points. */
  point: boolean;
}

/** Whether an element is a module (drawn as a block with ports, opened to show its inner graph). */
export function isModule(element: Pick<Element, "type">, library: Library): boolean {
  return element.type === "module" || isModuleType(own(library, element.type));
}

/** The type a module block shows: `RigidBody`, or for a user submodel its name (`module cell`). */
export function moduleTypeLabel(element: Pick<Element, "type" | "module">): string {
  return element.type === "module" ? `module ${element.module ?? "?"}` : element.type;
}

/**
 * The ports of a module element, in the order the block shows them: for a RigidBody one per
 * point, then `omega` and `com`; for a CompliantJoint `a`, `b`, `wa`, `wb`; for a user
 * submodel its ports. Empty for an element that is not a module.
 */
export function modulePorts(doc: ModelDocument, library: Library, element: Element): ModulePort[] {
  if (element.type === "module") {
    const sub = element.module ? own(doc.modules, element.module) : undefined;
    return Object.entries(sub?.ports ?? {}).map(([name, p]) => ({
      name,
      dimension: p.dimension ?? 1,
      description: `inner ${p.port ? `${p.element} (${p.port})` : p.element}`,
      point: false,
    }));
  }
  const spec = own(library, element.type);
  if (!spec || !isModuleType(spec)) return [];
  const out: ModulePort[] = [];
  if (spec.points) {
    for (const name of Object.keys(element.points ?? {})) {
      out.push({ name, dimension: spec.points.dimension, description: `point ${name}: ${spec.points.description}`, point: true });
    }
  }
  for (const p of spec.module_ports ?? []) out.push({ name: p.name, dimension: p.dimension, description: p.description, point: false });
  return out;
}

/** The bonds attached at one port of an element. */
export function bondsAtPort(doc: ModelDocument, elementId: string, port: string): Bond[] {
  return doc.bonds.filter((b) => (b.from === elementId && b.from_port === port) || (b.to === elementId && b.to_port === port));
}

/**
 * The port a new bond takes at a module. The port the gesture named (`port`) when there is one;
 * else the first port with no bond yet, among those of `dimension` when the other end asks for
 * one. Throws a CommandError naming the element and its ports when there is none.
 */
export function pickModulePort(
  doc: ModelDocument,
  library: Library,
  elementId: string,
  wanted: { port?: string | null; dimension?: number } = {},
): ModulePort {
  const element = findElement(doc, elementId);
  if (!element) throw new CommandError(`no element ${elementId}`);
  const ports = modulePorts(doc, library, element);
  const names = ports.map((p) => `${p.name} [${p.dimension}]`).join(", ");
  if (ports.length === 0) {
    throw new CommandError(`${elementId} has no ports${element.type === "module" ? ` (its module ${element.module ?? "?"} lists none)` : ""}; a bond cannot attach to it`);
  }
  if (wanted.port) {
    const p = ports.find((q) => q.name === wanted.port);
    if (!p) throw new CommandError(`${elementId} has no port ${wanted.port}; its ports are ${names}`);
    if (wanted.dimension !== undefined && p.dimension !== wanted.dimension) {
      throw new CommandError(`port ${p.name} of ${elementId} takes bonds of dimension ${p.dimension}, the other end ${wanted.dimension}; pick a port of dimension ${wanted.dimension}`);
    }
    return p;
  }
  const fits = ports.filter((p) => wanted.dimension === undefined || p.dimension === wanted.dimension);
  const free = fits.find((p) => bondsAtPort(doc, elementId, p.name).length === 0);
  if (free) return free;
  const which = wanted.dimension !== undefined ? ` of dimension ${wanted.dimension}` : "";
  throw new CommandError(`${elementId} has no free port${which}; drag the bond onto one of its ports (${names}) to attach it there`);
}

const FIXED_PORT_NAMES = (doc: ModelDocument, library: Library, element: Element) =>
  new Set(modulePorts(doc, library, element).filter((p) => !p.point).map((p) => p.name));

function withPoints(doc: ModelDocument, id: string, points: Record<string, Value[]>, bonds = doc.bonds): ModelDocument {
  return {
    ...doc,
    elements: doc.elements.map((e) => (e.id === id ? { ...e, points } : e)),
    bonds,
  };
}

function bodyOf(doc: ModelDocument, library: Library, id: string): Element {
  const element = findElement(doc, id);
  if (!element) throw new CommandError(`no element ${id}`);
  if (!own(library, element.type)?.points) throw new CommandError(`${id} (${element.type}) has no points; only a RigidBody has`);
  return element;
}

/** A name for a new point of a body: P1, P2, ... not yet taken by one of its ports. */
export function freshPointName(doc: ModelDocument, library: Library, element: Element): string {
  const taken = new Set(modulePorts(doc, library, element).map((p) => p.name));
  for (let n = 1; ; n++) if (!taken.has(`P${n}`)) return `P${n}`;
}

/** Add a point (a new port) to a RigidBody, at the centre of mass unless `at` is given. */
export function addPoint(doc: ModelDocument, library: Library, id: string, at: Value[] = [0, 0, 0]): { doc: ModelDocument; name: string } {
  const body = bodyOf(doc, library, id);
  const name = freshPointName(doc, library, body);
  return { doc: withPoints(doc, id, { ...(body.points ?? {}), [name]: [...at] }), name };
}

/** Set a point's coordinates (body frame, from the centre of mass; each a number or an expression). */
export function setPoint(doc: ModelDocument, library: Library, id: string, name: string, at: Value[]): ModelDocument {
  const body = bodyOf(doc, library, id);
  if (!body.points || !hasOwn(body.points, name)) throw new CommandError(`${id} has no point ${name}`);
  if (at.length !== 3) throw new CommandError(`point ${name} of ${id} needs 3 coordinates (x, y, z)`);
  const old = own(body.points, name)!;
  if (old.length === at.length && old.every((v, i) => v === at[i])) return doc;
  return withPoints(doc, id, { ...body.points, [name]: [...at] });
}

/** Rename a point: the bonds at its port follow. */
export function renamePoint(doc: ModelDocument, library: Library, id: string, name: string, newName: string): ModelDocument {
  const body = bodyOf(doc, library, id);
  if (name === newName) return doc;
  if (!body.points || !hasOwn(body.points, name)) throw new CommandError(`${id} has no point ${name}`);
  if (!isIdentifier(newName)) throw new CommandError(`${JSON.stringify(newName)} is not a usable point name: start with a letter or _, then letters, digits or _`);
  if (hasOwn(body.points, newName) || FIXED_PORT_NAMES(doc, library, body).has(newName)) {
    throw new CommandError(`${id} has a port ${newName} already; choose another name`);
  }
  // Keep the points' order (it is the order of the ports on the block).
  const points = Object.fromEntries(Object.entries(body.points).map(([k, v]) => [k === name ? newName : k, v]));
  const bonds = doc.bonds.map((b) => {
    if (b.from !== id && b.to !== id) return b;
    const r: Bond = { ...b };
    if (b.from === id && b.from_port === name) r.from_port = newName;
    if (b.to === id && b.to_port === name) r.to_port = newName;
    return r.from_port === b.from_port && r.to_port === b.to_port ? b : r;
  });
  return withPoints(doc, id, points, bonds);
}

/** Remove a point (and its port); refused while a bond is attached there. */
export function removePoint(doc: ModelDocument, library: Library, id: string, name: string): ModelDocument {
  const body = bodyOf(doc, library, id);
  if (!body.points || !hasOwn(body.points, name)) throw new CommandError(`${id} has no point ${name}`);
  const attached = bondsAtPort(doc, id, name);
  if (attached.length) {
    throw new CommandError(`point ${name} of ${id} has bond${attached.length > 1 ? "s" : ""} ${attached.map((b) => b.id).join(", ")}; delete ${attached.length > 1 ? "them" : "it"} first`);
  }
  const points = { ...body.points };
  delete points[name];
  return withPoints(doc, id, points);
}

/** The bonds of a module element, by port (bonds naming no port or an unknown one under ""). */
export function bondsByPort(doc: ModelDocument, library: Library, element: Element): Map<string, Bond[]> {
  const out = new Map<string, Bond[]>(modulePorts(doc, library, element).map((p) => [p.name, []]));
  for (const b of bondsOf(doc, element.id)) {
    const port = (b.from === element.id ? b.from_port : b.to_port) ?? "";
    const key = out.has(port) ? port : "";
    if (!out.has(key)) out.set(key, []);
    out.get(key)!.push(b);
  }
  return out;
}
