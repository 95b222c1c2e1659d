import { memo, useState, type ReactNode } from "react";
import type { EditorStore } from "../core/store";
import { DataPanel } from "./DataPanel";
import { FitPanel } from "./FitPanel";
import { FrequencyPanel } from "./FrequencyPanel";
import { PowerView } from "./PowerView";
import { SensitivityPanel } from "./SensitivityPanel";
import { StudyPanel } from "./StudyPanel";
import "./power-study.css";

export type BottomTab = "plots" | "power" | "frequency" | "study" | "data" | "fit" | "sensitivity";

const TABS: [BottomTab, string, string][] = [
  ["plots", "Plots", "The result's signals over time"],
  ["power", "Power", "Power transactions and the energy balance of a run"],
  ["frequency", "Frequency", "The model linearised: Bode plot, poles and zeros, modes"],
  ["study", "Study", "A parameter study: one or two parameters over a grid, one measure"],
  ["sensitivity", "Sensitivity", "Which parameter moves which output, and when; Monte Carlo bands of drawn parameters"],
  ["data", "Data", "Measured data: upload or paste a CSV, plot its columns over the simulated signals"],
  ["fit", "Fit", "Fit parameters to measured data: the cost falling live, the fitted values ± std"],
];

/**
 * The bottom panel's tabs: the plots (given, as the editor builds them), the power view and the
 * parameter study. The plots stay mounted (their charts and picker keep their state); the power
 * view and the frequency domain are computed only while shown; a study keeps running while another tab is shown.
 */
export const BottomTabs = memo(function BottomTabs({ store, plots }: { store: EditorStore; plots: ReactNode }) {
  const [tab, setTab] = useState<BottomTab>("plots");
  const [studyOpened, setStudyOpened] = useState(false);
  const [fitOpened, setFitOpened] = useState(false);
  const [sensitivityOpened, setSensitivityOpened] = useState(false); // kept mounted: a Monte Carlo runs on while another tab is shown
  const choose = (t: BottomTab) => {
    setTab(t);
    if (t === "study") setStudyOpened(true);
    if (t === "data" || t === "fit") setFitOpened(true);
    if (t === "sensitivity") setSensitivityOpened(true);
  };
  return (
    <div className="bs-bottom-tabs" data-testid="bottom-tabs" data-tab={tab}>
      <nav className="bs-tab-bar" role="tablist">
        {TABS.map(([id, text, title]) => (
          <button key={id} type="button" role="tab" aria-selected={tab === id} className={tab === id ? "active" : ""} data-testid={`tab-${id}`} title={title} onClick={() => choose(id)}>
            {text}
          </button>
        ))}
      </nav>
      <div className="bs-tab-page" hidden={tab !== "plots"}>
        {plots}
      </div>
      {tab === "power" && (
        <div className="bs-tab-page">
          <PowerView store={store} />
        </div>
      )}
      {tab === "frequency" && (
        <div className="bs-tab-page">
          <FrequencyPanel store={store} />
        </div>
      )}
      {sensitivityOpened && (
        <div className="bs-tab-page" hidden={tab !== "sensitivity"}>
          <SensitivityPanel store={store} />
        </div>
      )}
      {studyOpened && (
        <div className="bs-tab-page" hidden={tab !== "study"}>
          <StudyPanel store={store} />
        </div>
      )}
      {/* Measured data and fits stay mounted once opened: a pasted file and a running fit are kept. */}
      {(tab === "data" || tab === "fit" || fitOpened) && (
        <>
          <div className="bs-tab-page" hidden={tab !== "data"}>
            <DataPanel store={store} />
          </div>
          <div className="bs-tab-page" hidden={tab !== "fit"}>
            <FitPanel store={store} />
          </div>
        </>
      )}
    </div>
  );
});
