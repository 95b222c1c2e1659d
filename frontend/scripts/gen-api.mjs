// Generate src/api/schema.gen.ts, the TypeScript types of the API, from the backend's OpenAPI
// schema (FastAPI's app.openapi(), read from the backend in ../.venv). `npm run gen:api` writes
// it; src/api/schema.test.ts fails when the committed file differs from what this produces.
import { execFileSync } from "node:child_process";
import { existsSync, mkdtempSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import openapiTS, { astToString } from "openapi-typescript";

const here = dirname(fileURLToPath(import.meta.url));
export const OUTPUT = resolve(here, "../src/api/schema.gen.ts");
const REPO = resolve(here, "../..");

/** The Python of the backend: BONDSTUDIO_PYTHON, else the repository's .venv. */
export function backendPython() {
  const py = process.env.BONDSTUDIO_PYTHON ?? join(REPO, ".venv", "bin", "python");
  if (!existsSync(py)) {
    throw new Error(`no backend Python at ${py}: run "make setup" (or set BONDSTUDIO_PYTHON) so the OpenAPI schema can be read`);
  }
  return py;
}

/** The OpenAPI schema as the backend serves it at /openapi.json. */
export function readOpenApi() {
  const data = mkdtempSync(join(tmpdir(), "bondstudio-openapi-"));
  try {
    const code = "import json; from bondstudio.api.app import create_app; print(json.dumps(create_app().openapi(), sort_keys=True))";
    const out = execFileSync(backendPython(), ["-c", code], {
      // BONDSTUDIO_BACKEND_SRC: read the schema of another copy of backend/ (e.g. a `git archive HEAD`).
      env: {
        ...process.env,
        BONDSTUDIO_DATA: data,
        BONDSTUDIO_LOG_LEVEL: "error",
        ...(process.env.BONDSTUDIO_BACKEND_SRC ? { PYTHONPATH: process.env.BONDSTUDIO_BACKEND_SRC } : {}),
      },
      encoding: "utf8",
      maxBuffer: 64 * 1024 * 1024,
    });
    return JSON.parse(out);
  } finally {
    rmSync(data, { recursive: true, force: true });
  }
}

const HEADER = `/**
 * GENERATED FILE: do not edit. The API's types, generated from the backend's OpenAPI schema
 * by frontend/scripts/gen-api.mjs (openapi-typescript). Regenerate with \`npm run gen:api\`;
 * src/api/schema.test.ts fails when this file and the backend drift apart.
 */
`;

/**
 * The schema without its prose (descriptions, summaries, titles): the generated file holds the
 * types only, so that rewording a docstring in the backend is not a drift. A field *named*
 * `description` or `title` has a schema object as its value, not a string, and stays.
 */
export function typesOnly(node) {
  if (Array.isArray(node)) return node.map(typesOnly);
  if (node === null || typeof node !== "object") return node;
  const out = {};
  for (const [k, v] of Object.entries(node)) {
    if ((k === "description" || k === "summary" || k === "title") && typeof v === "string") continue;
    if (k === "examples" || k === "example") continue;
    out[k] = typesOnly(v);
  }
  return out;
}

/** The text of schema.gen.ts for a schema. */
export async function generate(schema = readOpenApi()) {
  const ast = await openapiTS(typesOnly(schema), { alphabetize: true });
  return HEADER + "\n" + astToString(ast);
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const text = await generate();
  writeFileSync(OUTPUT, text);
  console.log(`wrote ${OUTPUT} (${text.length} bytes)`);
}
