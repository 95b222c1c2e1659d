/**
 * The editor's imports point one way: no module imports itself back through others (no cycle),
 * and the folders keep their layers. `core/` is framework-free (no React, no diagram library, no
 * ui/, canvas/ or hooks/); `hooks/` holds the React hooks over core's stores and imports neither
 * ui/ nor canvas/; `canvas/` draws and imports no ui/; `api/` talks to the server and imports no
 * ui/, canvas/ or hooks/; core/ reads the wire types of api/wire.ts and nothing else of api/.
 * Imports are read with a regular expression over each file of src/
 * (static, type-only and dynamic imports, and re-exports alike).
 */

import { readdirSync, readFileSync } from "node:fs";
import { dirname, join, relative, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { describe, expect, it } from "vitest";

const SRC = dirname(fileURLToPath(import.meta.url));
const EXTENSIONS = [".ts", ".tsx"];

/** `import x from "m"`, `import type {..} from "m"`, `export {..} from "m"`, `import "m"`, `import("m")`. */
const IMPORT = /(?:^|[;\s])(?:import|export)\s+(?:type\s+)?(?:[\w*{}\s,$]+?\s+from\s+)?["']([^"']+)["']|\bimport\(\s*["']([^"']+)["']\s*\)/g;

/** Every TypeScript file under `dir`, as paths relative to src/ (with `/`). */
function sourceFiles(dir = SRC): string[] {
  const out: string[] = [];
  for (const entry of readdirSync(dir, { withFileTypes: true })) {
    const path = join(dir, entry.name);
    if (entry.isDirectory()) out.push(...sourceFiles(path));
    else if (EXTENSIONS.some((x) => entry.name.endsWith(x)) && !entry.name.endsWith(".d.ts")) out.push(relative(SRC, path).split("\\").join("/"));
  }
  return out.sort();
}

/** What a file imports: bare package names as they are, local modules as paths relative to src/. */
export function importsOf(text: string, file: string, known: Set<string>): string[] {
  const out = new Set<string>();
  const code = text.replace(/\/\*[\s\S]*?\*\//g, "").replace(/(^|[^:"'`])\/\/.*$/gm, "$1");
  for (const m of code.matchAll(IMPORT)) {
    const spec = m[1] ?? m[2];
    if (!spec.startsWith(".")) {
      out.add(spec);
      continue;
    }
    const base = relative(SRC, resolve(SRC, dirname(file), spec)).split("\\").join("/");
    const hit = [base, ...EXTENSIONS.map((x) => base + x), ...EXTENSIONS.map((x) => `${base}/index${x}`)].find((p) => known.has(p));
    out.add(hit ?? base);
  }
  return [...out];
}

/** The import graph of src/: file -> the local files and packages it imports. */
function importGraph(): Map<string, string[]> {
  const files = sourceFiles();
  const known = new Set(files);
  return new Map(files.map((f) => [f, importsOf(readFileSync(join(SRC, f), "utf8"), f, known)]));
}

/** Every cycle of local imports, each as the files along it (first one repeated at the end). */
export function cyclesOf(graph: Map<string, string[]>): string[][] {
  const cycles: string[][] = [];
  const state = new Map<string, "open" | "done">();
  const stack: string[] = [];
  const visit = (f: string) => {
    state.set(f, "open");
    stack.push(f);
    for (const g of graph.get(f) ?? []) {
      if (!graph.has(g)) continue;
      if (state.get(g) === "open") cycles.push([...stack.slice(stack.indexOf(g)), g]);
      else if (!state.has(g)) visit(g);
    }
    stack.pop();
    state.set(f, "done");
  };
  for (const f of graph.keys()) if (!state.has(f)) visit(f);
  return cycles;
}

/** A folder of src/ and what it must not import (folders of src/, or packages). */
const FORBIDDEN: Record<string, string[]> = {
  "core/": ["react", "react-dom", "@xyflow/react", "ui/", "canvas/", "hooks/", "api/"],
  "hooks/": ["ui/", "canvas/", "@xyflow/react"],
  "canvas/": ["ui/"],
  "api/": ["react", "react-dom", "ui/", "canvas/", "hooks/"],
};

/** What a folder may import although a rule above forbids it: core/ reads the wire types (types only). */
const ALLOWED: Record<string, string[]> = {
  "core/": ["api/wire.ts", "api/schema.gen.ts"],
};

function matches(target: string, rule: string): boolean {
  return rule.endsWith("/") ? target.startsWith(rule) : target === rule || target.startsWith(`${rule}/`);
}

/** Imports that break the folders' layers, as "file -> import". */
export function forbiddenImports(graph: Map<string, string[]>): string[] {
  const out: string[] = [];
  for (const [file, imports] of graph) {
    if (/\.test\.tsx?$/.test(file)) continue; // a test may reach across (a component test renders a store)
    for (const [folder, rules] of Object.entries(FORBIDDEN)) {
      if (!file.startsWith(folder)) continue;
      const allowed = ALLOWED[folder] ?? [];
      for (const target of imports) {
        if (rules.some((r) => matches(target, r)) && !allowed.includes(target)) out.push(`${file} -> ${target}`);
      }
    }
  }
  return out;
}

describe("the import graph of src/", () => {
  const graph = importGraph();

  it("reads the imports it should", () => {
    // Guards the regular expression: these imports exist, in one-line and multi-line forms.
    expect(graph.get("main.tsx")).toEqual(expect.arrayContaining(["react", "core/store.ts", "ui/App.tsx"]));
    expect(graph.get("canvas/Canvas.tsx")).toEqual(expect.arrayContaining(["@xyflow/react", "core/commands.ts"]));
    expect(graph.size).toBeGreaterThan(80);
  });

  it("has no cycle", () => {
    expect(cyclesOf(graph).map((c) => c.join(" -> "))).toEqual([]);
  });

  it("keeps the folders' layers", () => {
    expect(forbiddenImports(graph)).toEqual([]);
  });
});

describe("the checks themselves", () => {
  const known = new Set(["core/a.ts", "core/b.ts", "ui/c.tsx"]);

  it("read static, type-only, multi-line, side-effect and dynamic imports", () => {
    const text = `import { x } from "./b";\nimport type {\n  Y,\n  Z,\n} from "../ui/c";\nimport "react";\nconst m = import("./b");\n// import { no } from "./gone";\nexport { w } from "@xyflow/react";`;
    expect(importsOf(text, "core/a.ts", known).sort()).toEqual(["@xyflow/react", "core/b.ts", "react", "ui/c.tsx"]);
  });

  it("find a cycle and a forbidden direction", () => {
    const g = new Map([["core/a.ts", ["core/b.ts", "api/wire.ts"]], ["core/b.ts", ["core/a.ts", "ui/c.tsx", "api/client.ts"]], ["ui/c.tsx", []]]);
    expect(cyclesOf(g)).toEqual([["core/a.ts", "core/b.ts", "core/a.ts"]]);
    expect(forbiddenImports(g)).toEqual(["core/b.ts -> ui/c.tsx", "core/b.ts -> api/client.ts"]);
  });
});
