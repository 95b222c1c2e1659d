import { describe, expect, it } from "vitest";
import { clampPanel, PANEL_LIMITS, PANEL_SIZES_KEY, readPanelSizes, writePanelSizes } from "./panelSizes";

function memory(): Storage {
  const m = new Map<string, string>();
  return { getItem: (k: string) => m.get(k) ?? null, setItem: (k: string, v: string) => void m.set(k, v) } as Storage;
}

describe("panel sizes kept per browser", () => {
  it("round-trips, clamped to each panel's limits", () => {
    const s = memory();
    writePanelSizes(s, { palette: 200, side: 400.6 });
    expect(readPanelSizes(s)).toEqual({ palette: 200, side: 401 });
    expect(clampPanel("side", 5)).toBe(PANEL_LIMITS.side.min);
    expect(clampPanel("palette", 1e6)).toBe(PANEL_LIMITS.palette.max);
  });

  it("leaves out what it cannot read: junk, strings, unknown panels, prototype names", () => {
    const s = memory();
    s.setItem(PANEL_SIZES_KEY, "{not json");
    expect(readPanelSizes(s)).toEqual({});
    s.setItem(PANEL_SIZES_KEY, JSON.stringify({ side: "300", bottom: null, toString: 5, plots: 400, view3d: 10 }));
    expect(readPanelSizes(s)).toEqual({ view3d: PANEL_LIMITS.view3d.min });
    expect(readPanelSizes(null)).toEqual({});
  });
});
