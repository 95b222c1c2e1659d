// @vitest-environment jsdom
/**
 * A parameter's field takes a value with a unit (issue #18): "10 mm" in a parameter in m is
 * stored as 0.01 (and its slider stays); "5 N" is refused naming the parameter, the value kept.
 */
import { cleanup, fireEvent, render, screen } from "@testing-library/react";
import { afterEach, describe, expect, it } from "vitest";
import { setModelParameter } from "../core/commands";
import { emptyDocument } from "../core/document";
import { EditorStore } from "../core/store";
import { Parameters } from "./Parameters";

afterEach(cleanup);

function store() {
  const doc = setModelParameter(emptyDocument(), "x0", { value: 0.05, min: 0, max: 0.1, unit: "m" });
  return new EditorStore(doc);
}

function type(text: string) {
  const input = screen.getByTestId("parameter-value-x0") as HTMLInputElement;
  input.focus();
  fireEvent.change(input, { target: { value: text } });
  fireEvent.keyDown(input, { key: "Enter" });
}

describe("a parameter's value with a unit", () => {
  it("stores 10 mm as 0.01 m, one undo step, the slider kept", () => {
    const s = store();
    render(<Parameters store={s} onTune={() => {}} />);
    type("10 mm");
    expect(s.getState().doc.parameters.x0.value).toBe(0.01);
    expect(screen.getByTestId("slider-x0")).toBeTruthy();
    s.undo();
    expect(s.getState().doc.parameters.x0.value).toBe(0.05);
  });

  it("refuses a unit of another dimension, naming the parameter", () => {
    const s = store();
    render(<Parameters store={s} onTune={() => {}} />);
    type("5 N");
    expect(s.getState().doc.parameters.x0.value).toBe(0.05);
    expect(JSON.stringify(s.getState())).toContain("parameter x0: N is not a unit of m");
  });
});
