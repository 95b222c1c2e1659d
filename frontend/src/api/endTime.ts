/**
 * Chooses a new model's end time from its time constants (issue #13). While a document that
 * was new (opened empty, never saved, not shared) keeps the end time it started with, each of
 * its analyses without errors asks the engine for its time scales (POST /api/linearize about
 * t = 0) and sets `simulation.t_end` to about five times the slowest (core/endTime.ts), told to
 * the user and marked beside the field (`endTimeChoice`). Once the user sets the end time (or
 * undoes the choice), or saves, the document's own end time is kept. Stale answers are dropped.
 */

import { analysisKey } from "../core/convert";
import { DEFAULT_SIMULATION, type ModelDocument } from "../core/document";
import { chosenEndTime, timeText, TIME_SCALES_SHOWN } from "../core/endTime";
import type { LinearizeOptions } from "../core/frequency";
import type { EditorStore } from "../core/store";
import { frequencyApi } from "./frequency";
import type { Analysis } from "./wire";

/** What the chooser asks of the engine: the linearisation's time scales. */
export interface TimeScalesClient {
  linearize(model: ModelDocument, options: LinearizeOptions, signal?: AbortSignal): Promise<{ time_scales?: unknown }>;
}

/** The slowest time scale of an answer, when it has one. */
function slowestOf(answer: { time_scales?: unknown }): number | null {
  const scales = answer.time_scales as { slowest?: unknown } | null | undefined;
  return scales && typeof scales.slowest === "number" ? scales.slowest : null;
}

export class EndTimeChooser {
  private loads = -1;
  /** Whether the open document's end time is still the chooser's to set. */
  private choosing = false;
  /** The end time the document has while the chooser owns it. */
  private expected: number | null = null;
  /** The last analysis looked at. */
  private seen: Analysis | null = null;
  private pending: AbortController | null = null;

  private timer: ReturnType<typeof setTimeout> | null = null;

  /** `settleMs`: how long an analysis must stay the latest before the engine is asked (edits come in bursts). */
  constructor(
    private readonly store: EditorStore,
    private readonly client: TimeScalesClient = frequencyApi,
    private readonly settleMs = 800,
  ) {}

  /** Watch the store; returns a function that stops watching. */
  start(): () => void {
    const unsubscribe = this.store.subscribe(() => this.onChange());
    this.onChange();
    return () => {
      unsubscribe();
      this.stop();
    };
  }

  private onChange(): void {
    const s = this.store.getState();
    if (s.loads !== this.loads) this.opened();
    if (!this.choosing) return;
    if (s.saved || s.readOnly || s.doc.simulation.t_end !== this.expected) return this.stop();
    if (s.openModule) return; // nothing is edited while a module's inside is shown
    // Each new analysis once: an edit keeps the old one shown (and "ok") until its own comes back.
    if (s.analysis === this.seen || s.analysisStatus !== "ok") return;
    this.seen = s.analysis;
    if (this.timer) clearTimeout(this.timer);
    this.timer = null;
    if (!s.analysis?.ok || !s.analysis.states?.length) return;
    const analysis = s.analysis;
    const key = analysisKey(s.doc);
    this.timer = setTimeout(() => {
      this.timer = null;
      const now = this.store.getState();
      // still the latest analysis, of the document as it is (an edit since is analysed anew)
      if (this.choosing && now.analysis === analysis && analysisKey(now.doc) === key) void this.ask(now.doc, key);
    }, this.settleMs);
  }

  /** A document was opened: it is the chooser's when it is new (empty, the default end time). */
  private opened(): void {
    const s = this.store.getState();
    this.loads = s.loads;
    this.pending?.abort();
    if (this.timer) clearTimeout(this.timer);
    this.timer = null;
    this.seen = null;
    this.choosing = !s.saved && !s.readOnly && s.doc.elements.length === 0 && s.doc.simulation.t_end === DEFAULT_SIMULATION.t_end;
    this.expected = s.doc.simulation.t_end;
    if (s.endTimeChoice) this.store.set({ endTimeChoice: null });
  }

  private stop(): void {
    this.choosing = false;
    this.pending?.abort();
    if (this.timer) clearTimeout(this.timer);
    this.timer = null;
  }

  private async ask(doc: ModelDocument, key: string): Promise<void> {
    this.pending?.abort();
    const pending = new AbortController();
    this.pending = pending;
    let slowest: number | null;
    try {
      // no inputs, outputs nor frequency grid to speak of: only the eigenvalues are wanted
      const options: LinearizeOptions = { inputs: [], outputs: [], at: { t: 0 }, frequencies: { start: 1, stop: 10, count: 2 } };
      slowest = slowestOf(await this.client.linearize(doc, options, pending.signal));
    } catch {
      return; // a model the engine cannot linearise keeps its end time
    }
    const s = this.store.getState();
    if (pending.signal.aborted || !this.choosing || analysisKey(s.doc) !== key || s.doc.simulation.t_end !== this.expected) return;
    const t = chosenEndTime(slowest);
    if (t === null || slowest === null) return;
    this.expected = t;
    if (t !== s.doc.simulation.t_end) {
      this.store.apply("Choose end time", (d) => ({ ...d, simulation: { ...d.simulation, t_end: t } }));
      this.store.notify(`End time set to ${timeText(t)}: about ${TIME_SCALES_SHOWN} times the slowest time constant (${timeText(slowest)}). Type your own in the model's settings to keep it.`);
    }
    this.store.set({ endTimeChoice: { t_end: t, slowest } });
  }
}
