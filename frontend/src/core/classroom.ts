/**
 * Classroom helpers, framework-free: replaying the SCAP steps of an analysis one at a time, what
 * the canvas draws over the document while a step is shown (the overlay), and applying a fix that
 * the server suggests as one edit of the document.
 */

import type { Analysis, CausalStep as WireStep, Fix } from "../api/wire";
import type { Bond, Element, ModelDocument, Parameter, Point } from "./document";
import { layOutMissing } from "./convert";
import { deepEqual } from "./history";
import type { CanvasOverlay, End } from "./overlay";

/** One SCAP step as `/api/analyze` answers it, or one the player adds for a problem. */
export interface CausalStep extends WireStep {
  /** Further elements to highlight (a problem's culprits); the editor's own, not the server's. */
  elements?: string[];
}

/** The state of the step player at step `index` (-1: before the first step). */
export interface StepView {
  index: number;
  total: number;
  step: CausalStep | null;
  /** Strokes placed by the steps up to and including this one. */
  strokes: Record<string, End>;
  /** Bonds this step forced, in the order the procedure reached them. */
  bonds: string[];
  /** Elements to highlight: the step's element, then those the strokes went through. */
  elements: string[];
  /** A step that chose a derivative causality or could only be forced (not preferred). */
  problem: boolean;
}

const isEnd = (s: string): s is End => s === "from" || s === "to";

/** Clamp a step index to -1 .. total - 1. */
export function clampStep(index: number, total: number): number {
  if (total <= 0) return -1;
  return Math.max(-1, Math.min(total - 1, Math.trunc(index)));
}

/** Replay the steps up to `index`: the strokes placed so far and what the step itself forced. */
export function stepView(steps: CausalStep[], index: number): StepView {
  const at = clampStep(index, steps.length);
  const strokes: Record<string, End> = {};
  for (let i = 0; i <= at; i++) {
    for (const f of steps[i].bonds ?? []) {
      if (!(f.bond in strokes) && isEnd(f.stroke)) strokes[f.bond] = f.stroke;
    }
  }
  const step = at >= 0 ? steps[at] : null;
  const bonds = (step?.bonds ?? []).map((f) => f.bond);
  const elements: string[] = [];
  const add = (id: string | null | undefined) => id && !elements.includes(id) && elements.push(id);
  add(step?.element);
  for (const f of step?.bonds ?? []) add(f.via);
  for (const id of step?.elements ?? []) add(id);
  return {
    index: at,
    total: steps.length,
    step,
    strokes,
    bonds,
    elements,
    problem: !!step && PROBLEM_RULES.has(step.rule),
  };
}

const PROBLEM_RULES = new Set(["storage-derivative", "arbitrary", "conflict", "derivative"]);

/**
 * The steps the player shows: the procedure's, then one for each causal conflict and each
 * derivative causality it ended with (highlighting the elements and bonds at fault, saying why).
 */
export function playerSteps(analysis: Analysis | null | undefined): CausalStep[] {
  const steps = [...((analysis?.steps ?? []) as CausalStep[])];
  for (const d of analysis?.diagnostics ?? []) {
    const rule = d.code === "causal-conflict" ? "conflict" : d.code === "derivative-causality" ? "derivative" : null;
    if (!rule) continue;
    steps.push({
      index: steps.length,
      rule,
      element: d.elements?.[0] ?? null,
      elements: d.elements ?? [],
      reason: `${rule === "conflict" ? "Conflict" : "Derivative causality"}: ${d.message}${d.hint ? `. ${d.hint[0].toUpperCase()}${d.hint.slice(1)}` : ""}`,
      bonds: (d.bonds ?? []).map((b) => ({ bond: b, stroke: analysis?.causality?.[b] ?? "", via: null })),
    });
  }
  return steps;
}

/** The overlay that shows one step on the canvas. */
export function stepOverlay(view: StepView): CanvasOverlay {
  return { mode: "steps", strokes: view.strokes, elements: view.elements, bonds: view.bonds };
}

/** Diagnostics for which `/api/classroom/fixes` offers a remedy. */
export function hasFixableProblem(analysis: Analysis | null | undefined): boolean {
  return (analysis?.diagnostics ?? []).some((d) => d.code === "causal-conflict" || d.code === "derivative-causality");
}

/** Fields the server fills in with defaults; a record equal but for these is unchanged. */
function same(a: unknown, b: unknown): boolean {
  const clean = (v: unknown): unknown => {
    if (Array.isArray(v)) return v.map(clean);
    if (v && typeof v === "object") {
      const out: Record<string, unknown> = {};
      for (const [k, x] of Object.entries(v as Record<string, unknown>)) {
        if (x === null || x === undefined || x === "") continue;
        if (k === "dimension" && x === 1) continue;
        out[k] = clean(x);
      }
      return out;
    }
    return v;
  };
  return deepEqual(clean(a), clean(b));
}

/** Records by id of `next`, keeping the editor's object wherever the server's one means the same. */
function merge<T extends { id: string }>(old: T[], next: T[]): T[] {
  const byId = new Map(old.map((r) => [r.id, r]));
  return next.map((r) => {
    const o = byId.get(r.id);
    return o && same(o, r) ? o : r;
  });
}

/**
 * The document with a fix applied: the fix's elements, bonds and parameters, every record the
 * fix did not change kept as it was (so the undo step holds only the change), everything else of
 * the editor's document (layout, plots, the exercise flag) untouched. New elements are placed
 * next to the bond they were inserted on: the new junction at its middle, the new C or R beside.
 */
export function applyFix(doc: ModelDocument, fix: Pick<Fix, "model">): ModelDocument {
  const m = fix.model as Partial<ModelDocument>;
  const elements = merge(doc.elements, (m.elements ?? []) as Element[]);
  const bonds = merge(doc.bonds, (m.bonds ?? []) as Bond[]);
  const parameters: Record<string, Parameter> = {};
  for (const [k, p] of Object.entries((m.parameters ?? {}) as Record<string, Parameter>)) {
    parameters[k] = doc.parameters[k] && same(doc.parameters[k], p) ? doc.parameters[k] : p;
  }
  const positions: Record<string, Point> = { ...(doc.layout.elements ?? {}) };
  const known = new Set(doc.elements.map((e) => e.id));
  const fresh = elements.filter((e) => !known.has(e.id));
  const pos = (id: string) => positions[id];
  for (const e of fresh.filter((x) => x.type === "0" || x.type === "1")) {
    // The junction splits an old bond: it sits between the old bond's two ends.
    const ends = bonds.filter((b) => b.from === e.id || b.to === e.id).map((b) => (b.from === e.id ? b.to : b.from));
    const old = ends.filter((id) => known.has(id) && pos(id));
    if (old.length >= 2) {
      const [a, b] = [pos(old[0]), pos(old[1])];
      positions[e.id] = { x: Math.round((a.x + b.x) / 40) * 20, y: Math.round((a.y + b.y) / 40) * 20 };
    }
  }
  for (const e of fresh.filter((x) => x.type !== "0" && x.type !== "1")) {
    const j = bonds.find((b) => b.to === e.id || b.from === e.id);
    const jid = j ? (j.to === e.id ? j.from : j.to) : null;
    const at = jid ? positions[jid] : undefined;
    if (!jid || !at) continue;
    // Beside the junction, across the bond it split, on the side with more room.
    const ends = bonds.filter((b) => (b.from === jid || b.to === jid) && b !== j).map((b) => positions[b.from === jid ? b.to : b.from]).filter(Boolean);
    let n = { x: 0, y: 1 };
    if (ends.length >= 2) {
      const dx = ends[1].x - ends[0].x;
      const dy = ends[1].y - ends[0].y;
      const len = Math.hypot(dx, dy) || 1;
      n = { x: -dy / len, y: dx / len };
    }
    const others = Object.entries(positions).filter(([id]) => id !== jid && id !== e.id).map(([, p]) => p);
    const room = (sx: number) => {
      const q = { x: at.x + sx * n.x * 80, y: at.y + sx * n.y * 80 };
      return Math.min(Infinity, ...others.map((p) => Math.hypot(p.x - q.x, p.y - q.y)));
    };
    const side = room(1) >= room(-1) ? 1 : -1;
    positions[e.id] = { x: Math.round((at.x + side * n.x * 80) / 20) * 20, y: Math.round((at.y + side * n.y * 80) / 20) * 20 };
  }
  for (const id of Object.keys(positions)) if (!elements.some((e) => e.id === id)) delete positions[id];
  return layOutMissing({ ...doc, elements, bonds, parameters, layout: { ...doc.layout, elements: positions } });
}

/** One term of a state equation's sum, and what it comes from. */
export interface EquationTerm {
  latex: string;
  bonds?: string[];
  elements?: string[];
}

/** A state equation or a definition as `/api/analyze` answers it, with where it comes from. */
export interface TracedEquation {
  state?: string;
  name?: string;
  latex: string;
  bonds?: string[];
  elements?: string[];
  terms?: EquationTerm[] | null;
}

/** The overlay that traces a term (or a whole equation) to its bonds and elements. */
export function traceOverlay(t: { bonds?: string[]; elements?: string[] }): CanvasOverlay {
  return { mode: "trace", bonds: [...(t.bonds ?? [])], elements: [...(t.elements ?? [])] };
}

/** The state equations that use a bond (in one of their terms, or anywhere in them). */
export function equationsUsing(analysis: Analysis | null | undefined, bond: string): TracedEquation[] {
  const eqs = (analysis?.equations ?? []) as TracedEquation[];
  return eqs.filter((e) => (e.bonds ?? []).includes(bond) || (e.terms ?? []).some((t) => (t.bonds ?? []).includes(bond)));
}

/** The figures of the paper a model's plots reproduce, with the plots that show each one. */
export function figuresOf(doc: Pick<ModelDocument, "plots">): { figure: string; plots: string[] }[] {
  const out: { figure: string; plots: string[] }[] = [];
  for (const p of doc.plots ?? []) {
    if (!p.figure) continue;
    const f = out.find((x) => x.figure === p.figure);
    if (f) f.plots.push(p.title);
    else out.push({ figure: p.figure, plots: [p.title] });
  }
  return out;
}
