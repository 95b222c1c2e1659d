/**
 * The step player's step, shared with following the teacher live (ui/Follow.tsx): the step
 * player tells which step it shows (`show`, sent when the teacher leads) and takes the step to
 * show from the teacher (`follow`; null when not following). Framework-free: the step player
 * reads `remote` through `subscribe`.
 */
export class StepLink {
  shown = -1;
  remote: number | null = null;
  private listeners = new Set<() => void>();
  private shownListeners = new Set<(step: number) => void>();

  subscribe = (listener: () => void): (() => void) => {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  };

  getRemote = (): number | null => this.remote;

  /** The step the teacher shows (null: stop following it). */
  follow(step: number | null): void {
    if (step === this.remote) return;
    this.remote = step;
    this.listeners.forEach((l) => l());
  }

  /** The step player shows `step` (-1: the start). */
  show(step: number): void {
    if (step === this.shown) return;
    this.shown = step;
    this.shownListeners.forEach((l) => l(step));
  }

  onShown(listener: (step: number) => void): () => void {
    this.shownListeners.add(listener);
    return () => this.shownListeners.delete(listener);
  }
}

export const stepLink = new StepLink();
