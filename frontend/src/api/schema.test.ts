import { readFileSync } from "node:fs";
import { describe, expect, it } from "vitest";
// @ts-expect-error: a plain .mjs script, no type declarations
import { generate, OUTPUT } from "../../scripts/gen-api.mjs";

describe("generated API types", () => {
  it("match the backend's OpenAPI schema (run `npm run gen:api` after an API change)", async () => {
    const committed = readFileSync(OUTPUT as string, "utf8");
    const fresh = (await generate()) as string;
    // Compare line by line so that a failure shows where the schema moved.
    expect(committed.split("\n")).toEqual(fresh.split("\n"));
  }, 120_000);

  it("are marked as generated", () => {
    expect(readFileSync(OUTPUT as string, "utf8").slice(0, 200)).toMatch(/GENERATED FILE: do not edit/);
  });
});
