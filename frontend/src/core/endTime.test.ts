import { describe, expect, it } from "vitest";
import { chosenEndTime, niceNumber, timeText } from "./endTime";

describe("a new model's end time from its time constants", () => {
  it("rounds to 1, 2 or 5 times a power of ten, the nearest on a log scale", () => {
    expect([1, 1.4, 1.5, 3, 3.3, 7, 8, 0.0031, 420].map(niceNumber)).toEqual([1, 1, 2, 2, 5, 5, 10, 0.002, 500]);
  });

  it("spans about five slowest time scales", () => {
    // a mass on a damper: tau = I/R = 2/0.5 = 4 s -> 20 s
    expect(chosenEndTime(4)).toBe(20);
    // an RC circuit: tau = 1 kOhm * 1 uF = 1 ms -> 5 ms
    expect(chosenEndTime(1e-3)).toBe(0.005);
    // an undamped oscillator's period 2 pi sqrt(m/k) with m = 1, k = 400: 0.314 s -> 1.57 -> 2 s
    expect(chosenEndTime((2 * Math.PI) / 20)).toBe(2);
  });

  it("stays between 1 ms and 1000 s", () => {
    expect(chosenEndTime(1e-6)).toBe(1e-3);
    expect(chosenEndTime(1e4)).toBe(1000);
  });

  it("chooses nothing without a time scale", () => {
    expect(chosenEndTime(null)).toBeNull();
    expect(chosenEndTime(undefined)).toBeNull();
    expect(chosenEndTime(0)).toBeNull();
    expect(chosenEndTime(Number.POSITIVE_INFINITY)).toBeNull();
  });

  it("says a time for people", () => {
    expect([timeText(20), timeText(0.005), timeText(0.2)]).toEqual(["20 s", "5 ms", "0.2 s"]);
  });
});
