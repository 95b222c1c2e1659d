/**
 * Where a run switched (issue #15), the pure part: the events read from a simulation's stats, the
 * marks of a time plot (ticks at the x of each switch, bands from a slide to its leave) and their
 * texts, checked against positions worked out by hand.
 */
import { describe, expect, it } from "vitest";
import { bandText, eventCountText, eventMarks, eventText, markAt, nearestTick, runNotesOf, ticksPath, timeToX, type RunEvent } from "./events";

const sw = (t: number, now = true, element: string | null = "floor", relation = "floor.q < 0"): RunEvent => ({ t, element, relation, now, kind: "switch" });
const at = (t: number, kind: RunEvent["kind"], now = false, element = "friction", relation = "b2.f > 0"): RunEvent => ({ t, element, relation, now, kind });

describe("run notes from stats", () => {
  it("reads the events in time order, the count and the warnings; drops entries that are not events", () => {
    const notes = runNotesOf({
      events: [sw(0.5, false), sw(0.25), { t: "x", relation: "r" }, { t: Infinity, relation: "r" }, null, { t: 1, relation: 3 }, { t: 2, relation: "step(t - 2)", element: null, now: true, kind: "odd" }],
      event_count: 4711,
      warnings: [{ code: "chattering", message: "the law of 'floor' chattered", severity: "warning", elements: ["floor", 7] }, { code: 5 }],
    });
    expect(notes.events.map((e) => e.t)).toEqual([0.25, 0.5, 2]);
    expect(notes.events[2]).toEqual({ t: 2, element: null, relation: "step(t - 2)", now: true, kind: "switch" });
    expect(notes.eventCount).toBe(4711);
    expect(notes.warnings).toEqual([{ code: "chattering", message: "the law of 'floor' chattered", severity: "warning", elements: ["floor"], bonds: [] }]);
  });

  it("reads no stats, or a count below the list, as what is listed", () => {
    expect(runNotesOf(undefined)).toEqual({ events: [], eventCount: 0, warnings: [] });
    expect(runNotesOf("events")).toEqual({ events: [], eventCount: 0, warnings: [] });
    expect(runNotesOf({ events: [sw(1), sw(2)], event_count: 1 }).eventCount).toBe(2);
  });
});

describe("the marks of a time plot", () => {
  const frame = { min: 0, max: 2.5, width: 500 };

  it("puts each switch at its time's x on a linear axis, those outside the window left out", () => {
    expect(timeToX(0.4515, frame)).toBeCloseTo(90.3, 10);
    expect(timeToX(2.5, frame)).toBe(500);
    const zoomed = { min: 1, max: 2, width: 400 };
    const { ticks, bands } = eventMarks([sw(0.4515), sw(0.4615, false), sw(1.2783), sw(1.2883, false), sw(2.0271), sw(2.0371, false)], zoomed, 2.5);
    expect(ticks.map((k) => k.x)).toEqual([(0.2783 / 1) * 400, (0.2883 / 1) * 400].map((x) => expect.closeTo(x, 9)));
    expect(bands).toEqual([]);
    expect(eventMarks([sw(1)], { min: 1, max: 1, width: 300 }, 1).ticks[0].x).toBe(0); // no span: the left edge
  });

  it("makes a band from each slide to the next leave of the same relation; one never let go runs to the end", () => {
    const events = [at(0, "slide"), at(0.2, "slide", false, "other", "x > 0"), sw(0.3, true, "friction", "b2.f > 0"), at(0.5, "leave", true), at(1.5, "slide"), at(2.0, "leave", true, "other", "x > 0")];
    const { ticks, bands } = eventMarks(events, frame, 2.5);
    expect(ticks.map((k) => k.x)).toEqual([60]);
    expect(bands.map((b) => [b.x0, b.x1, b.from.element, b.to?.t ?? null])).toEqual([
      [0, 100, "friction", 0.5],
      [40, 400, "other", 2.0],
      [300, 500, "friction", null],
    ]);
    // Zoomed in: clipped to the window; a band wholly outside it is left out.
    const zoomed = eventMarks(events, { min: 0.4, max: 1.0, width: 600 }, 2.5).bands;
    expect(zoomed.map((b) => [Math.round(b.x0), Math.round(b.x1)])).toEqual([
      [0, 100],
      [0, 600],
    ]);
  });

  it("ticks an end stop's impacts and bands its rest until the body leaves", () => {
    const stop = (t: number, kind: RunEvent["kind"], now = true) => at(t, kind, now, "floor", "floor.q <= 0");
    const events = [stop(0.4515, "impact"), stop(0.9031, "impact"), stop(1.3546, "impact"), stop(1.3546, "rest"), stop(2.0, "leave", false)];
    const { ticks, bands } = eventMarks(events, frame, 2.5);
    expect(ticks.map((k) => k.x)).toEqual([90.3, 180.62, 270.92].map((x) => expect.closeTo(x, 9)));
    expect(bands.map((b) => [b.x0, b.x1, b.from.kind, b.to?.kind])).toEqual([[expect.closeTo(270.92, 9), 400, "rest", "leave"]]);
    expect(eventText(events[0])).toBe("t = 0.4515 s · floor: floor.q <= 0 impact");
    expect(eventText(events[3])).toBe("t = 1.355 s · floor: floor.q <= 0 at rest on the stop");
    expect(bandText(bands[0])).toBe("held from t = 1.355 s to 2 s · floor: floor.q <= 0");
    expect(runNotesOf({ events: [{ t: 1, relation: "floor.q <= 0", kind: "rest", now: true }] }).events[0].kind).toBe("rest");
  });

  it("a leave with no slide before it makes no band", () => {
    expect(eventMarks([at(0.5, "leave", true)], frame, 2.5)).toEqual({ ticks: [], bands: [] });
  });

  it("draws many ticks as one path, one stroke per pixel, and finds the nearest to the pointer", () => {
    const ticks = [10.2, 10.4, 30.9, 55].map((x) => ({ x, event: sw(x) }));
    expect(ticksPath(ticks, 9)).toBe("M10.5 0v9M31.5 0v9M55.5 0v9");
    expect(nearestTick(ticks, 0)?.x).toBe(10.2);
    expect(nearestTick(ticks, 20)?.x).toBe(10.4);
    expect(nearestTick(ticks, 21)?.x).toBe(30.9);
    expect(nearestTick(ticks, 1000)?.x).toBe(55);
    expect(nearestTick([], 3)).toBeNull();
  });

  it("finds the mark under the pointer: a tick within a few px, else the band holding it", () => {
    const { ticks, bands } = eventMarks([sw(0.5), at(1, "slide"), at(1.5, "leave", true)], { min: 0, max: 2.5, width: 500 }, 2.5);
    expect(markAt(ticks, bands, 104)).toEqual({ tick: ticks[0] });
    expect(markAt(ticks, bands, 107)).toBeNull();
    expect(markAt(ticks, bands, 250)).toEqual({ band: bands[0] });
    expect(markAt(ticks, bands, 301)).toBeNull();
  });
});

describe("texts", () => {
  it("says when, whose law, which relation and which way", () => {
    expect(eventText(sw(0.4515236409857087))).toBe("t = 0.4515 s · floor: floor.q < 0 → true");
    expect(eventText(sw(0.46150983, false))).toBe("t = 0.4615 s · floor: floor.q < 0 → false");
    expect(eventText(sw(1, true, null, "step(t - 1) > 0"))).toBe("t = 1 s · step(t - 1) > 0 → true");
    expect(eventText(at(0, "slide"))).toBe("t = 0 s · friction: b2.f > 0 held (sliding on the switch)");
    expect(eventText(at(0.3648638, "leave", true))).toBe("t = 0.3649 s · friction: b2.f > 0 let go → true");
    const [band, open] = eventMarks([at(0, "slide"), at(0.3648638, "leave", true), at(1.66, "slide")], { min: 0, max: 10, width: 100 }, 10).bands;
    expect(bandText(band)).toBe("held from t = 0 s to 0.3649 s · friction: b2.f > 0");
    expect(bandText(open)).toBe("held from t = 1.66 s to the end · friction: b2.f > 0");
  });

  it("counts the events, and says so when the list is capped", () => {
    expect(eventCountText(0, 0)).toBe("");
    expect(eventCountText(1, 1)).toBe("1 switching event");
    expect(eventCountText(12, 12)).toBe("12 switching events");
    expect(eventCountText(1000, 4711)).toBe("1000 of 4711 switching events");
  });
});
