/**
 * The class assignment the editor has open, if any: which one, when it was opened, and for
 * which load of the document (the store's `loads` count), so that opening another model ends it
 * without anyone having to clear it. The exercise mode asks `openedAssignment` on Check: an
 * exercise opened from an assignment posts each Check as a submission (graded on the server).
 */

export interface OpenedAssignment {
  id: string;
  classId: string;
  kind: "model" | "exercise";
  title: string;
  /** `Date.now()` when it was opened: the submission's time taken counts from here. */
  openedAt: number;
  /** The store's `loads` once the assignment's document was loaded. */
  loads: number;
}

interface HasLoads {
  getState(): { loads: number };
}

const opened = new WeakMap<object, OpenedAssignment>();

export function setOpenedAssignment(store: HasLoads, a: Omit<OpenedAssignment, "loads" | "openedAt"> & { openedAt?: number }): OpenedAssignment {
  const value = { openedAt: Date.now(), ...a, loads: store.getState().loads };
  opened.set(store, value);
  return value;
}

/** The assignment open in this store, while its document is the one loaded (else null). */
export function openedAssignment(store: HasLoads): OpenedAssignment | null {
  const a = opened.get(store);
  return a && a.loads === store.getState().loads ? a : null;
}

/** Seconds since the assignment was opened (what a submission reports as the time taken). */
export function secondsSince(a: OpenedAssignment, now = Date.now()): number {
  return Math.max(0, Math.round((now - a.openedAt) / 100) / 10);
}
