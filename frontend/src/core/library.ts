/**
 * The element library as the editor receives it from `GET /api/elements`.
 *
 * Nothing here lists element types: the palette and the parameter forms are built from the
 * server's answer. These helpers only read that answer.
 */

import { dict } from "./keys";

export interface ParameterSpec {
  name: string;
  description: string;
  unit: string;
  /** A number or an expression; a vector for a parameter of `dimension` > 1. */
  default?: number | string | (number | string)[] | null;
  kind: "value" | "law";
  variables: string[];
  choice?: string | null;
  /** 1 for a scalar; n for a vector of n values (one value stands for all n). */
  dimension?: number;
  /** The element must give it (a new element starts with the default). */
  required?: boolean;
}

/** A named port of a module type and the dimension of the bonds it takes. */
export interface PortSpec {
  name: string;
  dimension: number;
  description: string;
}

/** Ports that come from an element's `points` (a RigidBody): one per point, named as the point. */
export interface PointsSpec {
  dimension: number;
  unit: string;
  description: string;
  /** The points a new element starts with. */
  default: Record<string, number[]>;
}

export interface ElementType {
  type: string;
  name: string;
  category: "source" | "storage" | "resistor" | "two-port" | "junction" | string;
  causality: string;
  causality_description?: string;
  description?: string;
  ports: string[];
  parameters: ParameterSpec[];
  state?: string | null;
  modulated?: boolean;
  min_bonds?: number;
  max_bonds?: number | null;
  /** For a module type: its fixed ports with their dimensions. */
  module_ports?: PortSpec[];
  /** For a module type whose points make ports (RigidBody); those ports come first. */
  points?: PointsSpec | null;
}

export type Library = Record<string, ElementType>;

/** Index a list from the server by type name, keeping its order in `order`. */
export function indexLibrary(types: ElementType[]): { library: Library; order: string[] } {
  // No prototype: an element's type is user text, and `library["constructor"]` must be undefined.
  const library: Library = dict(types.map((t) => [t.type, t]));
  return { library, order: types.map((t) => t.type) };
}

export function isJunction(t: ElementType | undefined): boolean {
  return t?.category === "junction";
}

/** Two-ports name their ports in bonds (`p1`, `p2`); one-ports and junctions do not. */
export function isTwoPort(t: ElementType | undefined): boolean {
  return !!t && t.category !== "module" && t.ports.length >= 2;
}

/** A module type of the library (RigidBody, CompliantJoint): drawn as a block with its ports. */
export function isModuleType(t: ElementType | undefined): boolean {
  return t?.category === "module";
}

/** Parameters of a type grouped: plain ones alone, alternatives (same `choice`) together. */
export function parameterGroups(t: ElementType): ParameterSpec[][] {
  const groups: ParameterSpec[][] = [];
  const byChoice = new Map<string, ParameterSpec[]>();
  for (const p of t.parameters) {
    if (!p.choice) {
      groups.push([p]);
      continue;
    }
    let g = byChoice.get(p.choice);
    if (!g) {
      g = [];
      byChoice.set(p.choice, g);
      groups.push(g);
    }
    g.push(p);
  }
  return groups;
}

/**
 * The default parameters of a new element: each plain parameter's default, and for each group of
 * alternatives the first one that has a default.
 */
export function defaultParameters(t: ElementType): Record<string, number | string | (number | string)[]> {
  const out: Record<string, number | string | (number | string)[]> = {};
  for (const group of parameterGroups(t)) {
    const p = group.find((g) => g.default !== undefined && g.default !== null);
    if (p) out[p.name] = Array.isArray(p.default) ? [...p.default] : (p.default as number | string);
  }
  return out;
}

/**
 * A key that picks the type in the palette: the type's first character for the short names
 * (`I`, `C`, `R`, `0`, `1`), none for the rest unless unique. Computed from the library itself.
 */
export function paletteKeys(order: string[]): Record<string, string> {
  const keys: Record<string, string> = {};
  const used = new Set<string>();
  // Single-character types take their own character first.
  for (const type of order) {
    if (type.length === 1) {
      const k = type.toLowerCase();
      keys[type] = k;
      used.add(k);
    }
  }
  // Longer types take their first free character, in the order given.
  for (const type of order) {
    if (keys[type]) continue;
    for (const ch of type.toLowerCase()) {
      if (/[a-z0-9]/.test(ch) && !used.has(ch) && !RESERVED_KEYS.has(ch)) {
        keys[type] = ch;
        used.add(ch);
        break;
      }
    }
  }
  return keys;
}

/** Plain keys (no modifier) that editor commands use, so the palette never takes them. */
export const RESERVED_KEYS = new Set(["x", "o", "?"]);
