import { afterEach, beforeEach, describe, expect, it, vi } from "vitest";
import { followUrl, Throttle } from "./follow";
import { followFragment } from "../ui/Follow";

describe("Throttle", () => {
  beforeEach(() => vi.useFakeTimers());
  afterEach(() => vi.useRealTimers());

  it("sends at most once per interval and always sends the last value", () => {
    let now = 0;
    const sent: number[] = [];
    const t = new Throttle<number>(50, (v) => sent.push(v), () => now);
    t.push(1); // at once
    for (let i = 2; i <= 10; i++) {
      now += 5; // a drag: one move every 5 ms
      t.push(i);
    }
    expect(sent).toEqual([1]);
    now = 50;
    vi.advanceTimersByTime(50);
    expect(sent).toEqual([1, 10]); // the held moves replaced by the newest
    now = 200;
    t.push(11);
    expect(sent).toEqual([1, 10, 11]); // after a pause: at once again
    now = 210;
    t.push(12);
    t.cancel();
    vi.advanceTimersByTime(100);
    expect(sent).toEqual([1, 10, 11]);
  });

  it("keeps to 20 a second over a long drag", () => {
    let now = 0;
    const sent: number[] = [];
    const t = new Throttle<number>(50, (v) => sent.push(v), () => now);
    for (let i = 0; i < 1000; i++) {
      now = i; // a move every millisecond for one second
      vi.setSystemTime(now);
      t.push(i);
      vi.advanceTimersByTime(1);
    }
    now = 1100;
    vi.advanceTimersByTime(100);
    // (the values are the milliseconds they were pushed at: each send 49-50 ms after the one before)
    const gaps = sent.slice(1).map((v, i) => v - sent[i]);
    expect(Math.min(...gaps.slice(0, -1)), JSON.stringify(sent)).toBeGreaterThanOrEqual(49);
    expect(sent.length).toBeGreaterThanOrEqual(20);
    expect(sent[sent.length - 1]).toBe(999);
  });
});

describe("follow addresses", () => {
  it("builds the socket's address with the class id encoded", () => {
    expect(followUrl("c1", { protocol: "http:", host: "lan:8000" })).toBe("ws://lan:8000/api/classes/c1/live");
    expect(followUrl("a/b?c", { protocol: "https:", host: "x" })).toBe("wss://x/api/classes/a%2Fb%3Fc/live");
  });

  it("reads #follow=<class id> and nothing else", () => {
    expect(followFragment("#follow=AbC_12-x")).toBe("AbC_12-x");
    expect(followFragment("#follow=<script>")).toBeNull();
    expect(followFragment("#shared=abc")).toBeNull();
    expect(followFragment("")).toBeNull();
  });
});
