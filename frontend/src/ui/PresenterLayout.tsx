import { memo, useEffect, useRef, type ReactNode } from "react";
import { isExercise } from "../core/exercise";
import type { EditorStore } from "../core/store";
import { Diagnostics } from "./Diagnostics";
import { Equations } from "./Equations";
import { Exercise } from "./Exercise";
import { useEditorSelector } from "../hooks/useEditor";
import { ParameterSliders } from "./Parameters";
import { Plots } from "./Plots";
import { View3D } from "./View3D";
import "./presenter.css";

/**
 * Presenter mode's screen: the panels a teacher needs side by side, all on one projector-size
 * screen without scrolling the page: the bond graph, its causality and state equations, the
 * plots, the 3D view, and under them a strip of the parameter sliders. The palette and the editing
 * panels are not there (leaving presenter mode brings them back); a model without a 3D scene
 * gives that space to the plots. An exercise keeps its panel (the strokes stay hidden and the
 * class places them on the projected graph).
 *
 * `graph` is the editor's canvas (given, as the editor builds it); `fitGraph` fits the graph to
 * its panel, which is done whenever the panel changes size (on entering presenter mode, when the
 * slider strip appears for a model with sliders, when the window is resized).
 */
export const PresenterLayout = memo(function PresenterLayout({ store, graph, fitGraph, onRun, onStop, onTune }: {
  store: EditorStore;
  graph: ReactNode;
  fitGraph?: () => void;
  onRun: () => Promise<void>;
  /** The Stop beside Run (ui/StopButton.tsx stopWork). */
  onStop?: () => void;
  onTune: () => void;
}) {
  const { hasScene, exercise } = useEditorSelector(store, (s) => ({ hasScene: !!s.doc.scene, exercise: isExercise(s.doc) }));
  const graphPanel = useRef<HTMLElement>(null);
  useEffect(() => {
    const el = graphPanel.current;
    if (!el || !fitGraph || typeof ResizeObserver === "undefined") return;
    let t: ReturnType<typeof setTimeout> | undefined;
    const ro = new ResizeObserver(() => {
      clearTimeout(t);
      t = setTimeout(fitGraph, 150); // once the layout has settled
    });
    ro.observe(el);
    return () => {
      ro.disconnect();
      clearTimeout(t);
    };
  }, [fitGraph]);
  return (
    <main className={`bs-presenter-layout${hasScene ? " with-scene" : ""}`} data-testid="presenter-layout">
      <section ref={graphPanel} className="bs-panel bs-panel-graph" data-testid="panel-graph" aria-label="Bond graph">
        {graph}
      </section>
      <section className="bs-panel bs-panel-equations" data-testid="panel-equations" aria-label="Causality and state equations">
        {exercise && <Exercise store={store} />}
        <Diagnostics store={store} />
        <Equations store={store} />
      </section>
      <section className="bs-panel bs-panel-plots" data-testid="panel-plots" aria-label="Plots">
        <Plots store={store} onRun={onRun} onStop={onStop} fill />
      </section>
      {hasScene && (
        <section className="bs-panel bs-panel-3d" data-testid="panel-3d" aria-label="3D view">
          <View3D store={store} panel="minimized" />
        </section>
      )}
      <section className="bs-panel bs-panel-sliders" data-testid="panel-sliders" aria-label="Parameter sliders">
        <ParameterSliders store={store} onTune={onTune} />
      </section>
    </main>
  );
});
