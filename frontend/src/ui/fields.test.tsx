// @vitest-environment jsdom
/**
 * The side panel's text field: a value changed from elsewhere (a new model's end time chosen
 * from its time constants) does not overwrite what the user is typing; a double-click's focus
 * request focuses the field with its text selected (issue #13).
 */
import { cleanup, fireEvent, render, screen } from "@testing-library/react";
import { afterEach, describe, expect, it, vi } from "vitest";
import { Field } from "./Fields";

afterEach(cleanup);

describe("Field", () => {
  it("keeps what the user is typing when the value changes meanwhile, and commits it", () => {
    const onCommit = vi.fn();
    const { rerender } = render(<Field label="end time" testid="t_end" value="1" onCommit={onCommit} />);
    const input = screen.getByTestId("t_end") as HTMLInputElement;
    input.focus();
    fireEvent.change(input, { target: { value: "2" } });
    rerender(<Field label="end time" testid="t_end" value="0.5" onCommit={onCommit} />);
    expect(input.value).toBe("2");
    fireEvent.keyDown(input, { key: "Enter" });
    expect(onCommit).toHaveBeenCalledWith("2");
  });

  it("shows a value changed from elsewhere when the user is not typing in it", () => {
    const onCommit = vi.fn();
    const { rerender } = render(<Field label="end time" testid="t_end" value="1" onCommit={onCommit} />);
    const input = screen.getByTestId("t_end") as HTMLInputElement;
    rerender(<Field label="end time" testid="t_end" value="0.5" onCommit={onCommit} />);
    expect(input.value).toBe("0.5");
    input.focus(); // focused, nothing typed: still follows
    rerender(<Field label="end time" testid="t_end" value="20" onCommit={onCommit} />);
    expect(input.value).toBe("20");
    expect(onCommit).not.toHaveBeenCalled();
  });

  it("takes the focus with its text selected on a focus request", () => {
    const { rerender } = render(<Field label="inertance" testid="param-inertance" value="1.25" onCommit={() => {}} />);
    const input = screen.getByTestId("param-inertance") as HTMLInputElement;
    expect(document.activeElement).not.toBe(input);
    rerender(<Field label="inertance" testid="param-inertance" value="1.25" onCommit={() => {}} focusToken={1} />);
    expect(document.activeElement).toBe(input);
    expect([input.selectionStart, input.selectionEnd]).toEqual([0, 4]);
  });
});
