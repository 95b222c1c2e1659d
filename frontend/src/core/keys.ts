/**
 * Records keyed by user names (series, parameters, element and bond ids, port names), read and
 * built safely. A plain object inherits `constructor`, `toString`, `valueOf`... from
 * Object.prototype, and assigning to `__proto__` changes its prototype instead of adding a key, so
 * `result.series["constructor"]` is a function and a series named `__proto__` vanishes. Wire
 * objects (the document, the analysis, the result) stay objects because they are JSON; they are
 * read with `own` (own keys only) and new ones are built with `dict` (no prototype at all).
 */

/** The value under `key` when the record has it as its own key, else undefined. */
export function own<V>(record: Readonly<Record<string, V>> | null | undefined, key: string): V | undefined {
  return record != null && Object.hasOwn(record, key) ? record[key] : undefined;
}

/** Whether the record has `key` as its own key (not inherited from Object.prototype). */
export function hasOwn(record: object | null | undefined, key: string): boolean {
  return record != null && Object.hasOwn(record, key);
}

/**
 * A record with no prototype, so that any name is an ordinary key (`__proto__` included), filled
 * from `entries`. It serialises to JSON like any object.
 */
export function dict<V>(entries: Iterable<readonly [string, V]> = []): Record<string, V> {
  const out = Object.create(null) as Record<string, V>;
  for (const [k, v] of entries) out[k] = v;
  return out;
}

/** A copy of `record` with no prototype (a spread would give back Object.prototype). */
export function dictOf<V>(record: Readonly<Record<string, V>> | null | undefined): Record<string, V> {
  return dict(record ? Object.entries(record) : []);
}

/** Names that a plain object answers without having them: what the tests of user keys use. */
export const PROTOTYPE_NAMES = ["__proto__", "constructor", "toString", "hasOwnProperty", "valueOf", "isPrototypeOf", "propertyIsEnumerable", "toLocaleString", "__defineGetter__"] as const;
