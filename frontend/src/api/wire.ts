/**
 * The editor's names for what goes over the wire, each an alias of the type generated from the
 * server's OpenAPI schema (schema.gen.ts, `npm run gen:api`): one module, types only, so that
 * core/, api/ and the views read one definition and a change of the schema shows up at once in
 * `tsc`. Where the editor reads less than the server sends (or makes up an answer itself, as a
 * module's inner view does), the alias picks the fields it needs; nothing here is written out by
 * hand. The model document is the exception: the editor's own `ModelDocument` (core/document.ts)
 * has every list filled in, and types.check.ts checks it against the wire's.
 */

import type { components } from "./schema.gen";

type S = components["schemas"];

/**
 * The named fields of a generated type, without the `[key: string]: unknown` of a server model
 * that allows extra fields (the editor reads only the named ones).
 */
type Named<T> = { [K in keyof T as string extends K ? never : K]: T[K] };

/**
 * A problem the engine found, naming its elements, bonds or field (`/api/analyze`). Its severity
 * is read as any string, so that an error answer's problems (Problem) show as diagnostics too.
 */
export type Diagnostic = Omit<Named<S["Diagnostic"]>, "severity"> & { severity: string };

/** One entry of an error answer's `detail` (backend/bondstudio/api/errors.py). */
export type Problem = S["Problem"];

/** One SCAP step as `/api/analyze` answers it (its strokes read as strings, like the analysis's). */
export type CausalStep = Omit<Named<S["CausalStep"]>, "bonds"> & {
  bonds?: (Omit<Named<S["StepBond"]>, "stroke"> & { stroke: string })[];
};

/**
 * The answer of `POST /api/analyze`: causal strokes by bond, SCAP steps, states, equations.
 * Only `ok`, `causality` and `diagnostics` are always there (an inner view's analysis has no
 * steps or equations), and strokes are read as strings (the editor makes some up itself).
 */
export type Analysis = Pick<Named<S["AnalyzeResponse"]>, "ok"> & {
  /** Bond id -> the end its causal stroke is at ("from" or "to"). */
  causality: Record<string, string>;
  diagnostics: Diagnostic[];
  /** Storage element id -> its causality ("integral" or "derivative"). */
  storage?: Record<string, string>;
  steps?: CausalStep[];
} & Partial<Pick<Named<S["AnalyzeResponse"]>, "states" | "equations" | "definitions">>;

/**
 * The time series of `POST /api/simulate` (and of the live channel): values by series name, null
 * where the value is not a finite number. `partial` is the editor's own: true when only some
 * series were asked for (a slider pull answers only what is plotted). `stoppedAt` is the editor's
 * name for a stopped run's answer (the server's `partial: true` and `stopped_at`): the run was
 * stopped there and its series end at that time (core/stopping.ts).
 */
export type SimulationResult = Pick<S["SimulateResponse"], "t" | "series"> & { partial?: boolean; stoppedAt?: number } & Partial<RunNotes>;

/**
 * One switch of a law in a run (issue #15), as the server lists it in `stats.events`. The schema
 * types `stats` as a plain dictionary, so this shape (and RunNotes) is written out here and
 * checked as it is read (core/events.ts runNotesOf): a relation flipped ("switch", `now` its
 * truth after), or the state began ("slide") or ended ("leave", `now` the side it left to)
 * being held on its switch. `element` and `relation` are user text.
 */
export interface RunEvent {
  t: number;
  element: string | null;
  relation: string;
  now: boolean;
  kind: "switch" | "slide" | "leave" | "impact" | "rest";
}

/** What a run's stats say beside its series: its events (at most 1000 listed), how many there were, its warnings. */
export interface RunNotes {
  events: RunEvent[];
  eventCount: number;
  warnings: Diagnostic[];
}

/** What the server answers a simulation with (`POST /api/simulate`, the live channel's result), as the editor reads it. */
export type SimulateAnswer = Pick<S["SimulateResponse"], "t" | "series"> & Partial<Pick<S["SimulateResponse"], "partial" | "stopped_at" | "stats">>;

/** An integrator of the server's registry (the enum of the simulation settings' `method`). */
export type IntegratorName = S["Simulation"]["method"];

/** The integrators, in the registry's order; the compile-time check below keeps it complete. */
export const INTEGRATORS = ["LSODA", "Radau", "BDF", "RK45", "DOP853", "Euler", "RK4", "SymplecticEuler"] as const satisfies readonly IntegratorName[];
export const integratorsComplete: Exclude<IntegratorName, (typeof INTEGRATORS)[number]> extends never ? true : false = true;

/** The text as an integrator's name, or null when the registry has none of that name. */
export function integratorNamed(text: string): IntegratorName | null {
  return (INTEGRATORS as readonly string[]).includes(text) ? (text as IntegratorName) : null;
}

/** What a simulation may be asked for beyond the model (`POST /api/simulate`, the live channel). */
export type SimulateOptions = { [K in "parameters" | "t_end" | "points" | "method" | "series"]?: NonNullable<S["SimulateRequest"][K]> };

/** A model of the server's library (`GET /api/library`). */
export type LibraryEntry = S["LibraryEntry"];

/** A saved model as listed (`GET /api/models`). */
export type SavedModelInfo = S["SavedModelInfo"];

/** A graph drawn small, with no text: its elements' places and its bonds as indices (`?sketches=true`, the library). */
export type GraphSketch = S["GraphSketch"];

/** A saved model opened or saved, with its document as the server sends it (read with readDocument). */
export type SavedModel = S["SavedModelOut"];

/** One revision of a saved model. */
export type RevisionInfo = S["RevisionInfo"];

/** The 3D view's playback state (`/api/viewer/{session}`). */
export type ViewerState = S["ViewerState"];

/** A fix the server suggests for a causal problem (`POST /api/classroom/fixes`). */
export type Fix = S["Fix"];

/** The verdict on one stroke placed by hand (`POST /api/classroom/check`). */
export type StrokeCheck = S["StrokeCheck"];

/** The answer of `POST /api/classroom/check`. */
export type CheckResult = S["CheckResponse"];

/** One valid causal assignment, with the overrides that make it stick (`POST /api/classroom/assignments`). */
export type CausalAssignment = S["CausalAssignment"];

/** The answer of `POST /api/classroom/assignments`. */
export type AssignmentsResult = S["AssignmentsResponse"];

/** A class as its teacher or one of its students sees it (`/api/classes`; the join code to its teacher only). */
export type SchoolClass = S["ClassOut"];
/** A model or exercise assigned to a class. */
export type Assignment = S["AssignmentOut"];
/** An assignment opened: with the document of its revision, read-only. */
export type AssignmentOpened = S["AssignmentOpened"];
/** A student of a class. */
export type ClassMember = S["MemberOut"];
/** A submission as the server graded it. */
export type Submission = S["SubmissionOut"];
/** The teacher's dashboard of a class: per exercise, per student, done / stuck / not started. */
export type ClassDashboard = S["Dashboard"];
export type ExerciseProgress = S["ExerciseProgress"];
export type StudentProgress = S["StudentProgress"];
