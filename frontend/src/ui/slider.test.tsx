// @vitest-environment jsdom
/**
 * A parameter's slider (issue #13): a value is moved only by the user's pull, never by the
 * thumb's rounding; over more than two decades the slider is logarithmic.
 */
import { cleanup, fireEvent, render, screen } from "@testing-library/react";
import { afterEach, describe, expect, it, vi } from "vitest";
import { setModelParameter } from "../core/commands";
import { emptyDocument } from "../core/document";
import { EditorStore } from "../core/store";
import { SLIDER_STEPS, sliderPosition } from "../core/tuning";
import { ParameterSlider } from "./Parameters";

afterEach(cleanup);

function withKs1() {
  const doc = setModelParameter(emptyDocument(), "Ks1", { value: 100000, min: 1e3, max: 1e6, unit: "N/m" });
  const s = new EditorStore(doc);
  const p = s.getState().doc.parameters.Ks1 as { value: number; min: number; max: number };
  return { s, p };
}

describe("ParameterSlider", () => {
  it("touching the thumb where it is leaves 100000 alone (it was 99901)", () => {
    const { s, p } = withKs1();
    const onTune = vi.fn();
    render(<ParameterSlider store={s} name="Ks1" parameter={p} onTune={onTune} />);
    const slider = screen.getByTestId("slider-Ks1") as HTMLInputElement;
    expect(slider.dataset.scale).toBe("log");
    fireEvent.pointerDown(slider);
    // What the browser reports on a touch without a move: the thumb's own (rounded) position.
    fireEvent.change(slider, { target: { value: String(Math.round(sliderPosition(100000, 1e3, 1e6))) } });
    fireEvent.pointerUp(slider);
    expect(s.getState().doc.parameters.Ks1.value).toBe(100000);
    expect(s.history.canUndo).toBe(false);
    expect(onTune).not.toHaveBeenCalled();
  });

  it("a pull moves along decades: a third of the way is 1e4, the end is 1e6", () => {
    const { s, p } = withKs1();
    render(<ParameterSlider store={s} name="Ks1" parameter={p} onTune={() => {}} />);
    const slider = screen.getByTestId("slider-Ks1") as HTMLInputElement;
    fireEvent.change(slider, { target: { value: String(SLIDER_STEPS / 3) } });
    expect(s.getState().doc.parameters.Ks1.value).toBe(1e4);
    fireEvent.change(slider, { target: { value: String(SLIDER_STEPS) } });
    expect(s.getState().doc.parameters.Ks1.value).toBe(1e6);
  });
});
