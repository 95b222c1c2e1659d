/**
 * A value typed with a unit ("10 mm", "5 N/mm", "30 °") converted to a field's unit, as the
 * server converts a parameter's value (backend/bondstudio/core/units.py, with pint). This side
 * knows the SI units, their prefixes and a few others (min, h, deg, L, bar); a unit it does not
 * know is left to the server. Unit text is read by this small parser only (never evaluated).
 */

/** Exponents of kg, m, s, A, K, mol, cd. */
type Dimension = [number, number, number, number, number, number, number];
interface Unit { dim: Dimension; factor: number }

const D = (kg = 0, m = 0, s = 0, A = 0, K = 0): Dimension => [kg, m, s, A, K, 0, 0];

const SYMBOLS: Record<string, Unit> = {
  m: { dim: D(0, 1), factor: 1 },
  g: { dim: D(1), factor: 1e-3 },
  s: { dim: D(0, 0, 1), factor: 1 },
  A: { dim: D(0, 0, 0, 1), factor: 1 },
  K: { dim: D(0, 0, 0, 0, 1), factor: 1 },
  N: { dim: D(1, 1, -2), factor: 1 },
  Pa: { dim: D(1, -1, -2), factor: 1 },
  J: { dim: D(1, 2, -2), factor: 1 },
  W: { dim: D(1, 2, -3), factor: 1 },
  V: { dim: D(1, 2, -3, -1), factor: 1 },
  C: { dim: D(0, 0, 1, 1), factor: 1 },
  F: { dim: D(-1, -2, 4, 2), factor: 1 },
  H: { dim: D(1, 2, -2, -2), factor: 1 },
  Wb: { dim: D(1, 2, -2, -1), factor: 1 },
  "Ω": { dim: D(1, 2, -3, -2), factor: 1 },
  ohm: { dim: D(1, 2, -3, -2), factor: 1 },
  Hz: { dim: D(0, 0, -1), factor: 1 },
  rad: { dim: D(), factor: 1 },
  deg: { dim: D(), factor: Math.PI / 180 },
  "°": { dim: D(), factor: Math.PI / 180 },
  min: { dim: D(0, 0, 1), factor: 60 },
  h: { dim: D(0, 0, 1), factor: 3600 },
  L: { dim: D(0, 3), factor: 1e-3 },
  l: { dim: D(0, 3), factor: 1e-3 },
  bar: { dim: D(1, -1, -2), factor: 1e5 },
  "-": { dim: D(), factor: 1 },
  "%": { dim: D(), factor: 0.01 },
};
const PREFIXES: Record<string, number> = { p: 1e-12, n: 1e-9, "µ": 1e-6, u: 1e-6, m: 1e-3, c: 1e-2, d: 1e-1, k: 1e3, M: 1e6, G: 1e9 };
/** Symbols that take no prefix (min is not milli-inch; °, %, - are signs). */
const UNPREFIXED = new Set(["min", "h", "deg", "°", "%", "-", "bar"]);
const MAX_UNIT = 64;

function symbol(word: string): Unit | undefined {
  if (Object.prototype.hasOwnProperty.call(SYMBOLS, word)) return SYMBOLS[word];
  const prefix = PREFIXES[word[0]] === undefined ? undefined : word[0];
  const rest = word.slice(1);
  if (prefix !== undefined && rest && !UNPREFIXED.has(rest) && Object.prototype.hasOwnProperty.call(SYMBOLS, rest)) {
    const u = SYMBOLS[rest];
    return { dim: u.dim, factor: u.factor * PREFIXES[prefix] };
  }
  return undefined;
}

function times(a: Unit, b: Unit, sign: number): Unit {
  return { dim: a.dim.map((x, i) => x + sign * b.dim[i]) as Dimension, factor: sign > 0 ? a.factor * b.factor : a.factor / b.factor };
}

function power(a: Unit, n: number): Unit {
  return { dim: a.dim.map((x) => x * n) as Dimension, factor: a.factor ** n };
}

/** Unit text as a dimension and its factor to SI, or undefined when it is not one this side reads. */
export function readUnit(text: string): Unit | undefined {
  const t = text.trim().replace(/²/g, "^2").replace(/³/g, "^3").replace(/\*\*/g, "^");
  if (t.length === 0 || t.length > MAX_UNIT) return undefined;
  if (t === "-" || t === "1") return { dim: D(), factor: 1 };
  const tokens = t.match(/[A-Za-zµΩ°%]+|\^-?\d+|[*·/()]|\s+|-|\d+/g);
  if (!tokens || tokens.join("") !== t) return undefined;
  let i = 0;
  const next = () => tokens[i];
  const skip = () => { while (i < tokens.length && /^\s+$/.test(tokens[i])) i++; };
  const atom = (): Unit | undefined => {
    skip();
    let u: Unit | undefined;
    const tok = next();
    if (tok === "(") {
      i++;
      u = product();
      skip();
      if (next() !== ")") return undefined;
      i++;
    } else if (tok === "1") {
      i++;
      u = { dim: D(), factor: 1 };
    } else if (tok !== undefined && /^[A-Za-zµΩ°%]+$/.test(tok)) {
      i++;
      u = symbol(tok);
    }
    if (!u) return undefined;
    const exp = next();
    if (exp !== undefined && exp.startsWith("^")) {
      const n = Number(exp.slice(1));
      if (Math.abs(n) > 12) return undefined;
      i++;
      u = power(u, n);
    }
    return u;
  };
  const product = (): Unit | undefined => {
    let u = atom();
    while (u) {
      skip();
      const tok = next();
      if (tok === undefined || tok === ")") return u;
      let sign = 1;
      if (tok === "/") { sign = -1; i++; } else if (tok === "*" || tok === "·") i++;
      const b = atom();
      if (!b) return undefined;
      u = times(u, b, sign);
    }
    return undefined;
  };
  const u = product();
  skip();
  return u && i === tokens.length ? u : undefined;
}

const NUMBER_WITH_UNIT = /^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-zµΩ°%(].*?)\s*$/;

/** The result of reading a field's text for a value with a unit. */
export type WithUnit =
  | { kind: "none" } // not a number followed by a unit (a number, an expression)
  | { kind: "value"; value: number } // converted to the field's unit
  | { kind: "unknown" } // a unit this side does not read: the server converts it (model parameters)
  | { kind: "wrong"; message: string }; // a unit of another dimension

/** `"10 mm"` in a field whose unit is `m` -> 0.01; a wrong dimension says which. */
export function valueWithUnit(text: string, unit: string | undefined): WithUnit {
  const m = NUMBER_WITH_UNIT.exec(text);
  if (!m) return { kind: "none" };
  const typed = readUnit(m[2]);
  const target = unit && unit.trim() ? readUnit(unit) : { dim: D(), factor: 1 };
  if (!typed || !target) return { kind: "unknown" };
  if (typed.dim.some((x, i) => x !== target.dim[i])) {
    return { kind: "wrong", message: `${m[2]} is not a unit of ${unit && unit.trim() ? unit : "a number"}` };
  }
  const value = (Number(m[1]) * typed.factor) / target.factor;
  // rounded to 12 significant digits: 10 mm is 0.01, not 0.010000000000000002
  return { kind: "value", value: Number(value.toPrecision(12)) };
}
