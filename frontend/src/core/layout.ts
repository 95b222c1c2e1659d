/**
 * A small layered layout for graphs drawn without positions (the inner graph of a module): the
 * nodes in columns from left to right along the edges (power flows to the right), ordered in
 * each column to keep edges from crossing, each placed level with its neighbours where there is
 * room. Pure and deterministic: the same graph is always laid out the same way.
 *
 * The steps are those of Sugiyama's method, kept small: cycles broken by reversing the edges
 * that close them (depth-first, in input order); columns by longest path from the sources (or
 * as the caller gives them); an edge across several columns carried by a placeholder in each
 * column between, so that it bends around the nodes there (`bends`); the order in a column by
 * the median of the neighbours' places (a few sweeps both ways, the order with the fewest
 * crossings kept); then coordinates: columns as wide as their widest node, each column stacked
 * with gaps and shifted, a few times over, to bring its nodes level with their neighbours.
 */

export interface LayoutNode {
  id: string;
  width: number;
  height: number;
}

export interface LayoutEdge {
  from: string;
  to: string;
}

export interface LayoutOptions {
  /** Space between columns. */
  columnGap: number;
  /** Space between nodes of a column. */
  rowGap: number;
  /** Sweeps of the crossing reduction. */
  sweeps: number;
  /** The column of every node, when the caller has chosen them (else: longest path). */
  columns?: Record<string, number>;
}

export const DEFAULT_LAYOUT: LayoutOptions = { columnGap: 110, rowGap: 46, sweeps: 6 };

export interface Layout {
  /** Top-left corner of each node. */
  positions: Record<string, { x: number; y: number }>;
  /**
   * For each input edge (same index), the points it bends at on its way through the columns
   * between its ends, from `from` to `to`; empty for an edge between neighbouring columns.
   */
  bends: { x: number; y: number }[][];
  /** Column of each node, 0 at the left. */
  columns: Record<string, number>;
  width: number;
  height: number;
}

/** The edges with those that close a cycle reversed, so that the graph has no cycle. */
export function acyclic(ids: string[], edges: LayoutEdge[]): LayoutEdge[] {
  const out = new Map<string, number[]>();
  ids.forEach((id) => out.set(id, []));
  edges.forEach((e, i) => out.get(e.from)?.push(i));
  const state = new Map<string, 0 | 1 | 2>(); // unseen, on the path, done
  const reversed = new Set<number>();
  const visit = (start: string) => {
    // Iterative depth-first search (an inner graph may be a long chain).
    const stack: { id: string; next: number }[] = [{ id: start, next: 0 }];
    state.set(start, 1);
    while (stack.length) {
      const top = stack[stack.length - 1];
      const list = out.get(top.id) ?? [];
      if (top.next >= list.length) {
        state.set(top.id, 2);
        stack.pop();
        continue;
      }
      const i = list[top.next++];
      const to = edges[i].to;
      const s = state.get(to) ?? 0;
      if (s === 1) reversed.add(i);
      else if (s === 0 && out.has(to)) {
        state.set(to, 1);
        stack.push({ id: to, next: 0 });
      }
    }
  };
  for (const id of ids) if (!state.get(id)) visit(id);
  return edges.map((e, i) => (reversed.has(i) ? { from: e.to, to: e.from } : e));
}

/** Column of each node: the longest path to it from a node with no edge coming in. */
export function columnsOf(ids: string[], edges: LayoutEdge[]): Record<string, number> {
  const incoming = new Map<string, string[]>(ids.map((id) => [id, []]));
  const outgoing = new Map<string, string[]>(ids.map((id) => [id, []]));
  for (const e of edges) {
    if (!incoming.has(e.to) || !outgoing.has(e.from) || e.from === e.to) continue;
    incoming.get(e.to)!.push(e.from);
    outgoing.get(e.from)!.push(e.to);
  }
  const column: Record<string, number> = {};
  const waiting = new Map(ids.map((id) => [id, incoming.get(id)!.length]));
  const ready = ids.filter((id) => waiting.get(id) === 0);
  for (const id of ready) column[id] = 0;
  while (ready.length) {
    const id = ready.shift()!;
    for (const to of outgoing.get(id)!) {
      column[to] = Math.max(column[to] ?? 0, column[id] + 1);
      waiting.set(to, waiting.get(to)! - 1);
      if (waiting.get(to) === 0) ready.push(to);
    }
  }
  for (const id of ids) column[id] ??= 0; // only on a cycle, which acyclic() has removed
  // Pull sources right, next to what they feed (a source feeding only column 3 sits in column 2).
  for (const id of ids) {
    if (incoming.get(id)!.length > 0 || outgoing.get(id)!.length === 0) continue;
    column[id] = Math.max(0, Math.min(...outgoing.get(id)!.map((to) => column[to])) - 1);
  }
  return column;
}

function median(values: number[]): number {
  if (values.length === 0) return NaN;
  const v = [...values].sort((a, b) => a - b);
  const m = Math.floor(v.length / 2);
  return v.length % 2 ? v[m] : (v[m - 1] + v[m]) / 2;
}

/** Count the crossings between two neighbouring columns for an order (for the tests and sweeps). */
export function crossings(order: string[][], edges: LayoutEdge[], columns: Record<string, number>): number {
  const pos = new Map<string, number>();
  order.forEach((col) => col.forEach((id, i) => pos.set(id, i)));
  let n = 0;
  const spans = edges
    .filter((e) => columns[e.from] !== undefined && columns[e.to] !== undefined && Math.abs(columns[e.to] - columns[e.from]) === 1)
    .map((e) => (columns[e.from] < columns[e.to] ? [e.from, e.to] : [e.to, e.from]));
  for (let i = 0; i < spans.length; i++) {
    for (let j = i + 1; j < spans.length; j++) {
      const [a1, b1] = spans[i];
      const [a2, b2] = spans[j];
      if (columns[a1] !== columns[a2]) continue;
      const d1 = pos.get(a1)! - pos.get(a2)!;
      const d2 = pos.get(b1)! - pos.get(b2)!;
      if (d1 * d2 < 0) n++;
    }
  }
  return n;
}

/** Width and height of the placeholder that carries a long edge through a column. */
const DUMMY = { width: 0, height: 26 };

/** Lay out a graph in columns from left to right (see the module's comment). */
export function layeredLayout(nodes: LayoutNode[], edges: LayoutEdge[], options: Partial<LayoutOptions> = {}): Layout {
  const o = { ...DEFAULT_LAYOUT, ...options };
  const ids = nodes.map((n) => n.id);
  const known = new Set(ids);
  const kept = edges.map((e, i) => ({ e, i })).filter(({ e }) => known.has(e.from) && known.has(e.to) && e.from !== e.to);
  const dag = acyclic(ids, kept.map(({ e }) => e));
  const given = o.columns;
  const columns = given && ids.every((id) => Number.isInteger(given[id]) && given[id] >= 0) ? given : columnsOf(ids, dag);
  const count = Math.max(0, ...Object.values(columns)) + 1;
  const size = new Map<string, { width: number; height: number }>(nodes.map((n) => [n.id, n]));

  // An edge across several columns becomes a chain through placeholders, one per column between.
  const column = new Map<string, number>(ids.map((id) => [id, columns[id]]));
  const links: LayoutEdge[] = [];
  let dummies = 0;
  const chains: string[][] = edges.map(() => []); // the placeholders of each input edge, from its `from`
  dag.forEach((e, k) => {
    const [a, b] = columns[e.from] <= columns[e.to] ? [e.from, e.to] : [e.to, e.from];
    let prev = a;
    const chain: string[] = [];
    for (let c = columns[a] + 1; c < columns[b]; c++) {
      const d = `\u0000dummy${dummies++}`;
      column.set(d, c);
      size.set(d, DUMMY);
      links.push({ from: prev, to: d });
      chain.push(d);
      prev = d;
    }
    if (columns[a] !== columns[b]) links.push({ from: prev, to: b });
    const original = edges[kept[k].i];
    chains[kept[k].i] = original.from === a ? chain : chain.reverse();
  });
  const all = [...column.keys()];
  let order: string[][] = Array.from({ length: count }, () => []);
  for (const id of all) order[column.get(id)!].push(id); // input order to start with
  const left = new Map<string, string[]>(all.map((id) => [id, []]));
  const right = new Map<string, string[]>(all.map((id) => [id, []]));
  for (const l of links) {
    right.get(l.from)!.push(l.to);
    left.get(l.to)!.push(l.from);
  }
  const columnOf = Object.fromEntries(column);
  const sweep = (current: string[][], down: boolean) => {
    const next = current.map((c) => [...c]);
    const range = down ? [...Array(count).keys()].slice(1) : [...Array(count).keys()].reverse().slice(1);
    for (const c of range) {
      const ref = down ? c - 1 : c + 1;
      const pos = new Map(next[ref].map((id, i) => [id, i]));
      const key = new Map<string, number>();
      next[c].forEach((id, i) => {
        const near = (down ? left : right).get(id)!.map((n) => pos.get(n)!).filter((v) => v !== undefined);
        key.set(id, near.length ? median(near) : i);
      });
      const was = new Map(next[c].map((id, i) => [id, i]));
      next[c].sort((a, b) => key.get(a)! - key.get(b)! || was.get(a)! - was.get(b)!);
    }
    return next;
  };
  let best = crossings(order, links, columnOf);
  let current = order;
  for (let i = 0; i < o.sweeps && best > 0; i++) {
    current = sweep(current, i % 2 === 0);
    const n = crossings(current, links, columnOf);
    if (n < best) {
      best = n;
      order = current;
    }
  }

  // Vertical places: stacked in order, then pulled level with the neighbours on both sides a
  // few times, a column shifted as a whole so that its nodes keep their order and their gaps.
  const y = new Map<string, number>(); // centres
  const gapOf = (a: string, b: string) => (a.startsWith("\u0000") || b.startsWith("\u0000") ? o.rowGap / 2 : o.rowGap);
  const pack = (col: string[], wanted: (id: string) => number) => {
    let bottom = -Infinity;
    let prev: string | null = null;
    const packed: number[] = [];
    for (const id of col) {
      const h = size.get(id)!.height;
      const min = prev === null ? -Infinity : bottom + gapOf(prev, id) + h / 2;
      const w = wanted(id);
      const v = Number.isFinite(w) ? Math.max(w, min) : prev === null ? h / 2 : min;
      packed.push(v);
      bottom = v + h / 2;
      prev = id;
    }
    const shift = median(col.map((id, i) => wanted(id) - packed[i]).filter(Number.isFinite));
    col.forEach((id, i) => y.set(id, packed[i] + (Number.isFinite(shift) ? shift : 0)));
  };
  for (const col of order) pack(col, () => -Infinity);
  for (let i = 0; i < 8; i++) {
    const cols = i % 2 === 0 ? order : [...order].reverse();
    for (const col of cols) {
      pack(col, (id) => {
        const near = [...left.get(id)!, ...right.get(id)!].map((n) => y.get(n)!);
        return near.length ? median(near) : y.get(id)!;
      });
    }
  }

  const columnWidth = order.map((col) => Math.max(0, ...col.map((id) => size.get(id)!.width)));
  const columnX: number[] = [];
  for (let c = 0; c < count; c++) columnX.push(c === 0 ? 0 : columnX[c - 1] + columnWidth[c - 1] + o.columnGap);
  const positions: Record<string, { x: number; y: number }> = {};
  let top = Infinity;
  let maxY = -Infinity;
  for (const id of ids) {
    const n = size.get(id)!;
    const c = columns[id];
    const yy = y.get(id)! - n.height / 2;
    positions[id] = { x: columnX[c] + (columnWidth[c] - n.width) / 2, y: yy };
    top = Math.min(top, yy);
    maxY = Math.max(maxY, yy + n.height);
  }
  const dy = Number.isFinite(top) ? top : 0;
  for (const id of ids) positions[id] = { x: positions[id].x, y: Math.round(positions[id].y - dy) };
  const bends = chains.map((chain) =>
    chain.map((d) => ({ x: Math.round(columnX[column.get(d)!] + columnWidth[column.get(d)!] / 2), y: Math.round(y.get(d)! - dy) })),
  );
  const width = count ? columnX[count - 1] + columnWidth[count - 1] : 0;
  return { positions, bends, columns, width, height: Number.isFinite(maxY) ? maxY - top : 0 };
}

/** A node's box for placement: its top-left corner and its size. */
export interface PlacedBox {
  x: number;
  y: number;
  width: number;
  height: number;
}

function overlaps(a: PlacedBox, b: PlacedBox, gap: number): boolean {
  return a.x < b.x + b.width + gap && b.x < a.x + a.width + gap && a.y < b.y + b.height + gap && b.y < a.y + a.height + gap;
}

/**
 * Where a dropped node goes: `want` (its top-left corner) when its box there keeps `gap` clear
 * of every box in `taken`, else the nearest free point of the grid of `step` around it (the
 * nearest first; at equal distance the one above, then to the left). Pure: a drop on another
 * element lands beside it, never over it. Past `reach` steps away it gives `want` back.
 */
export function freeSpot(want: PlacedBox, taken: PlacedBox[], step: number, gap = 0, reach = 30): { x: number; y: number } {
  const candidates: { dx: number; dy: number; d: number }[] = [];
  for (let dy = -reach; dy <= reach; dy++) for (let dx = -reach; dx <= reach; dx++) candidates.push({ dx, dy, d: dx * dx + dy * dy });
  candidates.sort((a, b) => a.d - b.d || a.dy - b.dy || a.dx - b.dx);
  for (const c of candidates) {
    const box = { ...want, x: want.x + c.dx * step, y: want.y + c.dy * step };
    if (!taken.some((t) => overlaps(box, t, gap))) return { x: box.x, y: box.y };
  }
  return { x: want.x, y: want.y };
}
