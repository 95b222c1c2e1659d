// ESLint for the editor (`npm run lint`, in `make test`): ESLint's and typescript-eslint's
// recommended rules and React's rules of hooks, over src/ and e2e/. Syntax-only (no type
// information), so it stays fast: about 14 s of CPU for src/ and e2e/ (measured on this 2-core machine).
import js from "@eslint/js";
import { defineConfig } from "eslint/config";
import reactHooks from "eslint-plugin-react-hooks";
import tseslint from "typescript-eslint";

export default defineConfig(
  // Generated (npm run gen:api) or built: not written by hand.
  { ignores: ["dist/", "test-results/", "playwright-report/", "src/api/schema.gen.ts"] },
  js.configs.recommended,
  tseslint.configs.recommended,
  {
    files: ["**/*.{ts,tsx}"],
    plugins: { "react-hooks": reactHooks },
    rules: {
      "react-hooks/rules-of-hooks": "error",
      "react-hooks/exhaustive-deps": "error",
      // As tsc's noUnusedLocals: a name starting with _ is left out on purpose (`const { layout: _l, ...rest }`).
      "@typescript-eslint/no-unused-vars": ["error", { varsIgnorePattern: "^_", argsIgnorePattern: "^_", caughtErrorsIgnorePattern: "^_", ignoreRestSiblings: true }],
    },
  },
);
