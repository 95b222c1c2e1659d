/**
 * The editor's names for what goes over the wire: the answers of `/api/analyze` and
 * `/api/simulate` and the diagnostics in them. One module, types only, so that core/, api/ and
 * the views all read the same definitions without importing the store.
 */

export interface Diagnostic {
  code: string;
  message: string;
  severity: "error" | "warning" | "info" | string;
  elements?: string[];
  bonds?: string[];
  field?: string | null;
  hint?: string | null;
}

export interface Analysis {
  ok: boolean;
  causality: Record<string, "from" | "to" | string>;
  steps?: { index: number; rule: string; element?: string | null; bonds?: { bond: string; stroke: string; via?: string | null }[]; reason: string }[];
  states?: { name: string; [key: string]: unknown }[];
  /** Storage element id -> its causality ("integral" or "derivative"). */
  storage?: Record<string, string>;
  equations?: { state: string; latex: string }[];
  definitions?: { name: string; latex: string }[];
  diagnostics: Diagnostic[];
}

export interface SimulationResult {
  t: number[];
  /** Values by signal name; null where the value is not a finite number. */
  series: Record<string, (number | null)[]>;
  /** True when only some series were asked for (a slider pull answers only what is plotted). */
  partial?: boolean;
}
