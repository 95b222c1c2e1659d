/**
 * Keeps derived state in step with the document: after every edit (debounced) it asks the server
 * for the analysis (causality, equations, diagnostics); on request it simulates. Stale answers
 * are dropped: only the answer to the latest document is shown. Nothing here enters history.
 * A simulation in flight can be stopped (`stop`, the Stop button): over the live channel by its
 * stop message, over REST by the run id the request carried (`POST /api/runs/{run}/stop`); the
 * run then answers what it computed so far, shown as a partial result (`stoppedAt`).
 */

import { analysisKey } from "../core/convert";
import type { ModelDocument } from "../core/document";
import type { Analysis, SimulateOptions, SimulationResult } from "./wire";
import type { EditorStore } from "../core/store";
import { plottedSeries, resultKey } from "../core/results";
import { newRunId } from "../core/stopping";
import { api, ApiError } from "./client";

export interface EngineClient {
  analyze(model: ModelDocument, signal?: AbortSignal): Promise<Analysis>;
  /** `run`: the id by which `stopRun` can stop this run while it is in flight. */
  simulate(model: ModelDocument, options?: SimulateOptions, signal?: AbortSignal, run?: string): Promise<SimulationResult>;
  stopRun?(run: string): Promise<unknown>;
}

/** Something that answers simulation requests faster than REST, e.g. the WebSocket live channel. */
export interface LiveChannel {
  simulate(model: ModelDocument, options: SimulateOptions): Promise<SimulationResult>;
  /** Stop the run in flight on the channel (it answers what it computed so far). */
  stop?(): void;
}

export class EngineSync {
  private lastKey: string | null = null;
  /** The store's `loads` when `lastKey` was taken: a document opened again is analysed again. */
  private lastLoads = -1;
  private timer: ReturnType<typeof setTimeout> | null = null;
  private refreshTimer: ReturnType<typeof setTimeout> | null = null;
  private analyzeSeq = 0;
  private simSeq = 0;
  private simBusy = false;
  private simQueued: { since: number; onlyPlotted: boolean } | null = null;
  /** How the simulation in flight was sent, so that `stop` reaches it: the live channel, or REST with its run id. */
  private inFlight: { via: "live" } | { via: "rest"; run: string } | null = null;
  private stopAsked = false;
  live: LiveChannel | null = null;
  /** Whether a finished analysis without errors should start a simulation by itself. */
  autoSimulate = false;

  /**
   * Run the model just opened at once: its first analysis without errors starts one simulation
   * (a share link, a library model, the tour, a reload); after that, edits follow as usual (a
   * shown result is kept up to date).
   */
  runWhenAnalysed(): void {
    this.autoSimulate = true;
  }

  constructor(
    private readonly store: EditorStore,
    private readonly client: EngineClient = api,
    private readonly debounceMs = 250,
  ) {}

  /** Watch the store; returns a function that stops watching. */
  start(): () => void {
    const unsubscribe = this.store.subscribe(() => this.onChange());
    this.onChange();
    return () => {
      unsubscribe();
      if (this.timer) clearTimeout(this.timer);
      if (this.refreshTimer) clearTimeout(this.refreshTimer);
    };
  }

  private onChange(): void {
    const { doc, library, loads } = this.store.getState();
    if (Object.keys(library).length === 0) return; // not connected yet
    const key = analysisKey(doc);
    if (key === this.lastKey && loads === this.lastLoads) {
      this.refreshSoon();
      return;
    }
    this.lastKey = key;
    this.lastLoads = loads;
    if (this.timer) clearTimeout(this.timer);
    this.analyzeSeq++; // an analysis still on its way is of an older document: it is not shown
    this.store.set({ analysisStatus: "pending" });
    this.timer = setTimeout(() => void this.analyze(), this.debounceMs);
  }

  /**
   * A shown result whose document changed in a way that needs no new analysis (a parameter value,
   * an undone slider pull, the end time) is simulated again after a short pause.
   */
  private refreshSoon(): void {
    const s = this.store.getState();
    if (!s.result || !s.analysis?.ok || s.resultKey === null || s.resultKey === resultKey(s.doc)) return;
    if (this.refreshTimer) clearTimeout(this.refreshTimer);
    this.refreshTimer = setTimeout(() => {
      this.refreshTimer = null;
      const now = this.store.getState();
      if (now.result && now.resultKey !== resultKey(now.doc)) void this.simulate({ onlyPlotted: true });
    }, 3 * this.debounceMs);
  }

  /** Ask for the analysis of the current document now. */
  async analyze(): Promise<void> {
    this.timer = null;
    const seq = ++this.analyzeSeq;
    const doc = this.store.getState().doc;
    if (doc.elements.length === 0) {
      this.store.set({ analysis: null, analysisStatus: "idle" });
      return;
    }
    try {
      const analysis = await this.client.analyze(doc);
      if (seq !== this.analyzeSeq) return;
      this.store.set({ analysis, analysisStatus: "ok" });
      // Once a result is shown, an edit that still analyses fine updates it by itself.
      if (analysis.ok && (this.autoSimulate || this.store.getState().result)) {
        this.autoSimulate = false;
        void this.simulate();
      }
    } catch (e) {
      if (seq !== this.analyzeSeq) return;
      // A refused model (422) comes with diagnostics naming what is wrong: show them as analysis.
      if (e instanceof ApiError && e.status < 500) {
        this.store.set({
          analysis: { ok: false, causality: {}, diagnostics: e.problems.map((p) => ({ ...p, severity: p.severity ?? "error" })) },
          analysisStatus: "ok",
        });
      } else {
        this.store.set({ analysisStatus: "error", message: { kind: "error", text: `analysis failed: ${(e as Error).message}` } });
      }
    }
  }

  /** One simulation: over the live channel when there is one, else REST (also when it fails to connect). */
  private async run(doc: ModelDocument, series: string[] | null): Promise<SimulationResult> {
    const options: SimulateOptions = series ? { series } : {};
    if (this.live) {
      try {
        this.inFlight = { via: "live" };
        return await this.live.simulate(doc, options);
      } catch (e) {
        if (e instanceof ApiError || (e as Error).name === "SkippedError") throw e;
        this.live = null; // no live channel here: REST from now on
      }
    }
    if (this.stopAsked) throw new ApiError(422, [{ code: "stopped", severity: "error", message: "the simulation was stopped before it computed anything" }]);
    const run = newRunId();
    this.inFlight = { via: "rest", run };
    return this.client.simulate(doc, options, undefined, run);
  }

  /**
   * Stop the simulation in flight (the Stop button): it answers what it computed so far, which is
   * shown marked partial; a run asked for meanwhile is dropped, not started after it.
   */
  stop(): void {
    this.simQueued = null;
    const running = this.inFlight;
    if (!this.simBusy || !running) return;
    this.stopAsked = true;
    if (running.via === "live") this.live?.stop?.();
    // 404: it had ended meanwhile (its answer is on its way). Either way its answer is shown.
    else void this.client.stopRun?.(running.run).catch(() => undefined);
  }

  /**
   * Simulate the current document. While one simulation runs, further requests collapse into one
   * that runs when it ends, with the document as it is then (a fast slider drag never queues up).
   */
  async simulate(options: { onlyPlotted?: boolean } = {}): Promise<void> {
    const since = performance.now();
    if (this.simBusy) {
      // A full run asked for while a partial one runs stays full.
      const onlyPlotted = (this.simQueued?.onlyPlotted ?? true) && !!options.onlyPlotted;
      this.simQueued = { since: this.simQueued?.since ?? since, onlyPlotted };
      return;
    }
    this.simBusy = true;
    let start = since;
    let onlyPlotted = !!options.onlyPlotted;
    try {
      for (;;) {
        const seq = ++this.simSeq;
        this.stopAsked = false;
        const { doc, seriesNames, viewerSeries } = this.store.getState();
        const plotted = onlyPlotted ? plottedSeries(doc.plots, seriesNames) : null;
        // The 3D view moves with the plots: what its scene reads comes along.
        const series = plotted ? [...new Set([...plotted, ...viewerSeries.filter((s) => seriesNames.includes(s))])] : null;
        const running = this.run(doc, series); // sent before the view re-renders
        this.store.set({ simulationStatus: "pending" });
        try {
          const result = await running;
          if (seq === this.simSeq) {
            if (series) result.partial = true;
            this.store.set({
              result,
              resultKey: resultKey(doc),
              simulationStatus: "ok",
              simulationError: null,
              lastLatencyMs: performance.now() - start,
              ...(series ? {} : { seriesNames: Object.keys(result.series) }),
            });
          }
        } catch (e) {
          if (e instanceof ApiError && e.problems.some((p) => p.code === "stopped")) {
            // Stopped before its first step: nothing to show; the last result stays as it was.
            this.store.set({ simulationStatus: this.store.getState().result ? "ok" : "idle", simulationError: null });
            this.store.notify("Stopped before the simulation computed anything.");
          } else if ((e as Error).name !== "SkippedError") {
            this.store.set({ simulationStatus: "error", simulationError: (e as Error).message });
          }
        } finally {
          this.inFlight = null;
        }
        if (!this.simQueued) break;
        start = this.simQueued.since;
        onlyPlotted = this.simQueued.onlyPlotted;
        this.simQueued = null;
      }
    } finally {
      this.simBusy = false;
    }
  }
}
