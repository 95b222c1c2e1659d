/**
 * The Stop button beside Run (and beside Run study): one button for whatever the editor has in
 * flight, a simulation (over the live channel or REST) or a parameter study. A stopped simulation
 * answers what it computed so far, shown as a partial result ("Stopped at t = … s"); a stopped
 * study keeps the points that ran. A plain button: keyboard reachable, its text never HTML.
 */

import { memo } from "react";
import { studiesApi } from "../api/studies";
import type { EngineSync } from "../api/sync";
import type { EditorStore } from "../core/store";
import "./stop.css";

/** Stop everything in flight: the simulation, and the study the Study tab runs. */
export function stopWork(store: EditorStore, sync: Pick<EngineSync, "stop">): void {
  sync.stop();
  const study = store.getState().studyInFlight;
  if (study) void studiesApi.cancel(study).catch((e) => store.notify(`cannot stop the study: ${(e as Error).message}`, "error"));
}

export const StopButton = memo(function StopButton({ onStop, testid, disabled = false, title = "Stop: keep what was computed so far" }: { onStop: () => void; testid: string; disabled?: boolean; title?: string }) {
  return (
    <button type="button" className="bs-stop" data-testid={testid} disabled={disabled} title={title} aria-label="Stop" onClick={onStop}>
      ■ Stop
    </button>
  );
});
