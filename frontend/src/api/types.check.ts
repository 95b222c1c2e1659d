/**
 * Compile-time contract between the editor's own types and the generated API types
 * (schema.gen.ts): `npm run build` type-checks this file, so a change of the wire schema that
 * the editor does not follow fails the build. Nothing here runs. The aliases of wire.ts need no
 * check (they are the generated types); what is checked is the editor's own document, element
 * types and inner graph, and the wire types the editor reads more loosely (analysis, result).
 */
import type { KnownVersion, ModelDocument } from "../core/document";
import type { InnerGraph } from "../core/innerView";
import type { ElementType } from "../core/library";
import type { Analysis, SimulationResult } from "./wire";
import type { components } from "./schema.gen";

type S = components["schemas"];

/**
 * The schema is generated as the server answers (a field with a default is always there); in a
 * request such fields may be left out, so what the editor sends is checked against this.
 */
type Sendable<T> = T extends (infer U)[] ? Sendable<U>[] : T extends object ? { [K in keyof T]?: Sendable<T[K]> } : T;

// What the editor sends is what the server takes (the version is checked below: the server
// migrates older ones).
export const sendsDocument = (d: Omit<ModelDocument, "version">): Sendable<Omit<S["ModelDocument"], "version">> => d;
// What the server answers can be read as what the editor expects.
// (readDocument fills in the lists a server may leave out, so they may be missing here.)
export const readsDocument = (d: S["ModelDocument"]): Partial<ModelDocument> => d;
export const readsAnalysis = (a: S["AnalyzeResponse"]): Analysis => a;
export const readsElementType = (e: S["ElementType"]): ElementType => e;
export const readsResult = (r: S["SimulateResponse"]): SimulationResult => r;
export const readsInnerGraph = (g: S["InnerResponse"]): InnerGraph => g;
// The server's document version is one this editor reads.
export const knownVersion: S["ModelDocument"]["version"] extends KnownVersion ? true : false = true;
