/**
 * The editor's panel sizes, dragged by their borders and kept per browser (localStorage): the
 * palette's and the side panel's widths, the bottom panel's height (plots and 3D view) and the
 * 3D view's width inside it. A size never stored is the stylesheet's default (ui/layout.css).
 */

export type PanelName = "palette" | "side" | "bottom" | "view3d";

export type PanelSizes = Partial<Record<PanelName, number>>;

export const PANEL_SIZES_KEY = "bondstudio:panels";

/**
 * Limits in px. The palette's minimum keeps a type, its name and its key badge on one line; the
 * side panel's keeps a field's label, input and unit; the bottom's keeps a plot's toolbar and a
 * chart's axes; the 3D view's keeps viser's folded panel button and a little of the scene.
 */
export const PANEL_LIMITS: Record<PanelName, { min: number; max: number }> = {
  palette: { min: 150, max: 360 },
  side: { min: 260, max: 720 },
  bottom: { min: 140, max: 1400 },
  view3d: { min: 200, max: 1600 },
};

/** A size within its panel's limits, a whole number of px. */
export function clampPanel(name: PanelName, px: number): number {
  const { min, max } = PANEL_LIMITS[name];
  return Math.round(Math.min(max, Math.max(min, px)));
}

type KeyValue = Pick<Storage, "getItem" | "setItem">;

/** The kept sizes; anything unreadable or out of place is left out (that panel takes its default). */
export function readPanelSizes(storage: KeyValue | null): PanelSizes {
  let raw: unknown;
  try {
    raw = JSON.parse(storage?.getItem(PANEL_SIZES_KEY) ?? "{}");
  } catch {
    return {};
  }
  const out: PanelSizes = {};
  if (!raw || typeof raw !== "object") return out;
  for (const name of Object.keys(PANEL_LIMITS) as PanelName[]) {
    const v = Object.prototype.hasOwnProperty.call(raw, name) ? (raw as Record<string, unknown>)[name] : undefined;
    if (typeof v === "number" && Number.isFinite(v)) out[name] = clampPanel(name, v);
  }
  return out;
}

/** Keep the sizes (a full or unavailable storage keeps nothing, silently: sizes are a comfort). */
export function writePanelSizes(storage: KeyValue | null, sizes: PanelSizes): void {
  try {
    storage?.setItem(PANEL_SIZES_KEY, JSON.stringify(sizes));
  } catch {
    /* nothing kept */
  }
}
