// @vitest-environment jsdom
/**
 * The event marks over a time plot (issue #15): a tick per switch at its x, a band per held
 * interval, a tooltip on hover and focus that shows an element's name as text (a name holding
 * markup stays text), one path instead of a node per tick past MANY_EVENTS, and a simulation
 * answer keeping its stats' events and warnings.
 */
import { cleanup, fireEvent, render, screen } from "@testing-library/react";
import { afterEach, describe, expect, it } from "vitest";
import { simulationResult } from "../api/client";
import { MANY_EVENTS, type RunEvent } from "../core/events";
import { EventMarks } from "./EventMarks";

afterEach(cleanup);

const HOSTILE = "<img src=x onerror=alert(1)>";
const sw = (t: number, now = true, element: string | null = "floor"): RunEvent => ({ t, element, relation: `${element ?? "x"}.q < 0`, now, kind: "switch" });
const frame = { min: 0, max: 2.5, width: 500, height: 160 };

describe("EventMarks", () => {
  it("draws a tick at each switch's x and a band for the held interval", () => {
    const events: RunEvent[] = [sw(0.4515), sw(0.4615, false), { t: 1, element: "friction", relation: "b2.f > 0", now: false, kind: "slide" }, { t: 1.5, element: "friction", relation: "b2.f > 0", now: true, kind: "leave" }];
    const { container } = render(<EventMarks events={events} frame={frame} end={2.5} />);
    const marks = screen.getAllByTestId("event-mark");
    expect(marks).toHaveLength(2);
    expect(marks.map((m) => Number(m.querySelector("line")!.getAttribute("x1")))).toEqual([expect.closeTo(90.3, 9), expect.closeTo(92.3, 9)]);
    const band = screen.getByTestId("event-band").querySelector("rect")!;
    expect([band.getAttribute("x"), band.getAttribute("width"), band.getAttribute("height")]).toEqual(["200", "100", "160"]);
    // The pointer in the band, away from any tick, shows the band's tooltip.
    fireEvent.mouseMove(screen.getByTestId("event-strip"), { clientX: 250 });
    expect(screen.getByTestId("event-tip").textContent).toBe("held from t = 1 s to 1.5 s · friction: b2.f > 0");
    expect(container.querySelector("[data-testid=event-marks]")!.getAttribute("data-mode")).toBe("marks");
  });

  it("shows a hostile element name in the tooltip as text, on hover and on focus", () => {
    const { container } = render(<EventMarks events={[sw(0.4515, true, HOSTILE)]} frame={frame} end={2.5} />);
    const mark = screen.getByTestId("event-mark");
    const strip = screen.getByTestId("event-strip");
    expect(screen.queryByTestId("event-tip")).toBeNull();
    // jsdom lays nothing out: the strip's box is at 0, so clientX is the x in the plot area (the tick's is 90.3).
    fireEvent.mouseMove(strip, { clientX: 93 });
    expect(screen.getByTestId("event-tip").textContent).toBe(`t = 0.4515 s · ${HOSTILE}: ${HOSTILE}.q < 0 → true`);
    expect(container.querySelector("img")).toBeNull();
    fireEvent.mouseMove(strip, { clientX: 120 }); // nothing near
    expect(screen.queryByTestId("event-tip")).toBeNull();
    fireEvent.mouseMove(strip, { clientX: 90 });
    fireEvent.mouseLeave(strip);
    expect(screen.queryByTestId("event-tip")).toBeNull();
    fireEvent.focus(mark);
    expect(screen.getByTestId("event-tip").textContent).toContain(HOSTILE);
    expect(mark.getAttribute("aria-label")).toBe(`t = 0.4515 s · ${HOSTILE}: ${HOSTILE}.q < 0 → true`);
    expect(container.querySelector("img")).toBeNull();
  });

  it("past MANY_EVENTS draws the ticks as one path and tells the nearest one's time", () => {
    const n = MANY_EVENTS + 300;
    const events = Array.from({ length: n }, (_, i) => sw((2.5 * i) / (n - 1), i % 2 === 0));
    const { container } = render(<EventMarks events={events} frame={frame} end={2.5} />);
    expect(screen.queryAllByTestId("event-mark")).toHaveLength(0);
    expect(container.querySelectorAll("path")).toHaveLength(1);
    expect(container.querySelectorAll("line")).toHaveLength(0);
    expect(container.querySelector("[data-testid=event-marks]")!.getAttribute("data-ticks")).toBe(String(n));
    // 500 events over 500 px: one stroke per pixel column at most.
    expect(screen.getByTestId("event-path").getAttribute("d")!.split("M").length - 1).toBeLessThanOrEqual(501);
    fireEvent.mouseMove(screen.getByTestId("event-strip"), { clientX: 100 });
    const i = Math.round((100 / 500) * (n - 1)); // 99.8: the 100th tick is nearest
    expect(screen.getByTestId("event-tip").textContent).toBe(`t = ${Number(((2.5 * i) / (n - 1)).toPrecision(4))} s · floor: floor.q < 0 → ${i % 2 === 0}`);
    const path = screen.getByTestId("event-path-marks");
    fireEvent.focus(path);
    expect(screen.getByTestId("event-tip").textContent).toMatch(/^t = 0 s · floor/);
    fireEvent.keyDown(path, { key: "ArrowRight" });
    expect(screen.getByTestId("event-tip").textContent).toMatch(/→ false$/);
  });

  it("draws nothing when no event is in the window", () => {
    const { container } = render(<EventMarks events={[sw(3)]} frame={frame} end={3} />);
    expect(container.innerHTML).toBe("");
  });
});

describe("a simulation's answer", () => {
  it("keeps its stats' events, count and warnings; one with none has no such fields", () => {
    const r = simulationResult({ t: [0, 1], series: {}, stats: { events: [sw(0.4515)], event_count: 1, warnings: [{ code: "sliding", message: "the law of 'friction' ...", severity: "info", elements: ["friction"] }] } });
    expect(r.events).toEqual([sw(0.4515)]);
    expect(r.eventCount).toBe(1);
    expect(r.warnings?.map((d) => [d.code, d.elements])).toEqual([["sliding", ["friction"]]]);
    expect(simulationResult({ t: [0, 1], series: {}, stats: { nfev: 3 } })).toEqual({ t: [0, 1], series: {} });
  });
});
