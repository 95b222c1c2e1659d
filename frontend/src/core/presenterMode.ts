/**
 * Presenter mode as a small store, framework-free: React reads it with `usePresenter`
 * (hooks/usePresenter.ts).
 */

export const PRESENTER_KEY = "bondstudio:presenter";

/**
 * Presenter mode, on or off, for a projector: kept per browser, and shown as the class
 * `bs-presenter` on the root element so that every stylesheet can follow it. Views read it with
 * `usePresenter` (the editor swaps its layout for the presenter's, bonds draw thicker lines).
 */
export class PresenterMode {
  private on: boolean;
  private listeners = new Set<() => void>();

  constructor(
    private readonly storage: Pick<Storage, "getItem" | "setItem"> | null,
    private readonly root: { classList: DOMTokenList } | null,
  ) {
    this.on = storage?.getItem(PRESENTER_KEY) === "1";
    root?.classList.toggle("bs-presenter", this.on);
  }

  get = (): boolean => this.on;

  subscribe = (listener: () => void): (() => void) => {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  };

  set(on: boolean): void {
    if (on === this.on) return;
    this.on = on;
    this.storage?.setItem(PRESENTER_KEY, on ? "1" : "0");
    this.root?.classList.toggle("bs-presenter", on);
    for (const l of [...this.listeners]) l();
  }
}

/** This page's presenter mode. */
export const presenterMode = new PresenterMode(
  typeof window !== "undefined" ? window.localStorage : null,
  typeof document !== "undefined" ? document.documentElement : null,
);
