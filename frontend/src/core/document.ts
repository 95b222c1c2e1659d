/**
 * The model document (format `bondstudio-model`, version 1), as the editor holds it.
 *
 * The source of truth is the backend's pydantic model (backend/bondstudio/model/document.py);
 * `src/api/types.test.ts` checks at compile time that these types stay assignable to the ones
 * generated from the OpenAPI schema. No React here: this folder is the framework-free core.
 */

import type { IntegratorName } from "../api/wire";
import type { Domain } from "./domains";
import { own } from "./keys";

/** A number, or an expression in the safe expression language. */
export type Value = number | string;

/** An element parameter: a value, or on a vector bond a vector or a matrix (list of rows). */
export type ParameterValue = Value | Value[] | Value[][];

export interface Parameter {
  value: Value;
  unit?: string;
  description?: string;
  min?: number | null;
  max?: number | null;
}

export interface Element {
  id: string;
  type: string;
  label?: string | null;
  parameters?: Record<string, ParameterValue>;
  initial?: Value | Value[] | null;
  /** For type `module`: the submodel in `modules`. */
  module?: string | null;
  /** For a RigidBody: points where forces act. */
  points?: Record<string, Value[]> | null;
  /** A storage element's causality chosen by hand (default: integral preferred). */
  causality?: { kind: "integral" | "derivative"; strength?: "fixed" | "preferred" } | null;
  description?: string;
}

/** A power bond: `from` gives power, `to` takes it (half-arrow at `to`). */
export interface Bond {
  id: string;
  from: string;
  to: string;
  from_port?: string | null;
  to_port?: string | null;
  /** 1 for a scalar bond, n for a vector bond of n scalar bonds. */
  dimension?: number;
  /** The causal stroke chosen by hand: fixed (it stays) or preferred; none: SCAP places it. */
  causality?: { stroke: "from" | "to"; strength?: "fixed" | "preferred" } | null;
}

export interface Observer {
  name: string;
  integrand: string;
  initial?: Value;
  unit?: string;
  description?: string;
}

export interface Output {
  expression: string;
  unit?: string;
  description?: string;
}

export interface Simulation {
  t_end: number;
  points: number;
  method: IntegratorName;
  rtol: number;
  atol: number;
  max_step?: number | null;
}

export interface Plot {
  title: string;
  signals: string[];
  figure?: string | null;
}

export interface Point {
  x: number;
  y: number;
}

/** A port of a submodel: the inner element (and its port) an outer bond attaches to. */
export interface SubmodelPort {
  element: string;
  port?: string | null;
  /** 1 (the default) for scalar bonds, 3 for vector bonds of dimension 3, ... */
  dimension?: number;
}

/**
 * A bond graph used by reference: an element of type `module` names one of the document's
 * `modules`. The editor reads its ports and parameters; it does not edit it.
 */
export interface Submodel {
  description?: string;
  parameters?: Record<string, Parameter>;
  elements?: Element[];
  bonds?: Bond[];
  observers?: Observer[];
  outputs?: Record<string, Output>;
  ports?: Record<string, SubmodelPort>;
}

/** One measured column of a data set: its unit and one value per sample time. */
export interface DataColumn {
  unit?: string;
  description?: string;
  values: number[];
}

/**
 * A named table of measurements (backend/bondstudio/model/datasets.py): strictly increasing
 * times in s and columns of the same length; core/datasets.ts reads and edits them.
 */
export interface Dataset {
  description?: string;
  source?: string;
  time: number[];
  time_unit?: "s";
  columns: Record<string, DataColumn>;
  interpolation?: "linear" | "hold";
  outside?: "hold" | "zero" | "refuse";
}

/** Editor-only data; the engine never reads it. `elements` holds canvas positions by element id. */
export interface Layout {
  elements?: Record<string, Point>;
  [key: string]: unknown;
}

/**
 * Document versions this editor reads. Version 2 (vector bonds, modules) means the same as 1 for
 * everything the editor draws, so a document keeps the version it came with and a new one is
 * written as version 1, which every server that reads 2 migrates.
 */
export type KnownVersion = 1 | 2;

export interface ModelDocument {
  format: "bondstudio-model";
  version: KnownVersion;
  name: string;
  description?: string;
  parameters: Record<string, Parameter>;
  elements: Element[];
  bonds: Bond[];
  observers: Observer[];
  outputs: Record<string, Output>;
  simulation: Simulation;
  /** The physical domain whose units the editor shows (core/domains.ts); absent: "generic". */
  domain?: Domain;
  plots: Plot[];
  layout: Layout;
  /** Submodels used by elements of type `module` (kept as they are; the editor does not edit them). */
  modules?: Record<string, Submodel>;
  /** What the 3D view shows; never read by the engine. */
  scene?: Record<string, unknown> | null;
  /** Measured data sets by name (core/datasets.ts); laws read a column as NAME.COLUMN. */
  datasets?: Record<string, Dataset>;
}

export const FORMAT = "bondstudio-model";
/** The newest document version this editor reads. */
export const LATEST_VERSION: KnownVersion = 2;
/** The version of new documents. */
export const NEW_VERSION: KnownVersion = 1;

export const DEFAULT_SIMULATION: Simulation = {
  t_end: 1.0,
  points: 501,
  method: "LSODA",
  rtol: 1e-8,
  atol: 1e-10,
};

const IDENTIFIER = /^[A-Za-z_][A-Za-z0-9_]*$/;

/** Whether a name can be used in expressions (element ids, bond ids, parameter names). */
export function isIdentifier(name: string): boolean {
  return IDENTIFIER.test(name) && name.length <= 64;
}

/** A new, empty document. */
export function emptyDocument(name = "Untitled model"): ModelDocument {
  return {
    format: FORMAT,
    version: NEW_VERSION,
    name,
    description: "",
    parameters: {},
    elements: [],
    bonds: [],
    observers: [],
    outputs: {},
    simulation: { ...DEFAULT_SIMULATION },
    plots: [],
    layout: { elements: {} },
  };
}

/** The element of that id, or undefined. */
export function findElement(doc: ModelDocument, id: string): Element | undefined {
  return doc.elements.find((e) => e.id === id);
}

/** The bond of that id, or undefined. */
export function findBond(doc: ModelDocument, id: string): Bond | undefined {
  return doc.bonds.find((b) => b.id === id);
}

/** The bonds attached to an element, either end. */
export function bondsOf(doc: ModelDocument, elementId: string): Bond[] {
  return doc.bonds.filter((b) => b.from === elementId || b.to === elementId);
}

/** Position of an element on the canvas (layout), or undefined when it has none yet. */
export function positionOf(doc: ModelDocument, id: string): Point | undefined {
  const p = own(doc.layout.elements, id);
  return p && typeof p === "object" ? p : undefined;
}

/** The text an element shows on the canvas, in bond-graph notation: `I: JA`, `TF: r1A`, `0`, `1`. */
export function elementLabel(element: Pick<Element, "id" | "type" | "label">): string {
  if (element.type === "0" || element.type === "1") return element.type;
  const name = element.label && element.label.trim() !== "" ? element.label : element.id;
  return `${element.type}: ${name}`;
}

const NUMBER = /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/;

/** A field's text as a document value: a plain number becomes a number, anything else an expression. */
export function parseValue(text: string): ParameterValue | "" {
  const t = text.trim();
  if (t === "") return "";
  if (t.startsWith("[")) {
    try {
      return JSON.parse(t) as ParameterValue; // a vector or a matrix
    } catch {
      return t;
    }
  }
  return NUMBER.test(t) ? Number(t) : t;
}

/** A value as a field shows it. */
export function formatValue(v: ParameterValue | Value[] | null | undefined): string {
  if (v === null || v === undefined) return "";
  if (Array.isArray(v)) return JSON.stringify(v);
  return typeof v === "number" ? String(v) : v;
}
