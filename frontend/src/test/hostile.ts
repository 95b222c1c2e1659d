/**
 * A model whose every user name is one that a plain object already answers (`__proto__`,
 * `constructor`, `toString`, ...), with markup in its free text: what the tests of user keys and of
 * escaping load. It is a valid model (the server analyses and simulates it); its layout is empty,
 * so every position comes from the editor's own placement.
 */
import { readDocument } from "../core/convert";
import type { ModelDocument } from "../core/document";
import type { SimulationResult } from "../api/wire";

export const MARKUP = `<img src=x onerror="window.__pwned=1"><iframe srcdoc="<script>parent.__pwned=1</script>">`;

export function hostileDocument(): ModelDocument {
  return readDocument({
    format: "bondstudio-model",
    version: 1,
    name: `N ${MARKUP}`,
    description: `D ${MARKUP}`,
    parameters: {
      ["__proto__"]: { value: 1, unit: `kg ${MARKUP}`, min: 0.1, max: 10, description: MARKUP },
      hasOwnProperty: { value: 100, unit: "N/m", min: 1, max: 1000 },
      isPrototypeOf: { value: 2, unit: "N s/m", min: 0, max: 50 },
      valueOf: { value: 1, unit: "N" },
    },
    elements: [
      { id: "toString", type: "Se", label: MARKUP, parameters: { effort: "valueOf*sin(10*t)" } },
      { id: "hasOwnProperty", type: "1" },
      { id: "__proto__", type: "I", parameters: { inertance: 1 }, initial: 0 },
      { id: "constructor", type: "C", parameters: { stiffness: "hasOwnProperty" }, initial: 0 },
      { id: "valueOf", type: "R", parameters: { resistance: "isPrototypeOf" } },
    ],
    bonds: [
      { id: "__proto__b", from: "toString", to: "hasOwnProperty" },
      { id: "constructor_b", from: "hasOwnProperty", to: "__proto__" },
      { id: "toString_b", from: "hasOwnProperty", to: "constructor" },
      { id: "valueOf_b", from: "hasOwnProperty", to: "valueOf" },
    ],
    observers: [{ name: "toString", integrand: "constructor.f", unit: MARKUP }],
    outputs: { constructor: { expression: "constructor.e", unit: MARKUP }, propertyIsEnumerable: { expression: "valueOf.e" } },
    simulation: { t_end: 1, points: 51, method: "LSODA", rtol: 1e-8, atol: 1e-10 },
    plots: [{ title: MARKUP, signals: ["constructor", "__proto__", "toString", "__proto__.p", "constructor.q", "hasOwnProperty", "valueOf"] }],
  });
}

/** Its result as the server sends it (JSON.parse makes `__proto__` an own key), three points. */
export function hostileResult(): SimulationResult {
  const names = ["__proto__.p", "constructor.q", "toString", "constructor", "propertyIsEnumerable", "__proto__b.e", "__proto__b.f", "__proto__.E"];
  return JSON.parse(JSON.stringify({ t: [0, 0.5, 1], series: Object.fromEntries(names.map((n, i) => [n, [0, i, 2 * i]])) })) as SimulationResult;
}
