"""Every equation the engine writes for the library models renders in KaTeX (the editor's
renderer, from frontend/node_modules, installed by `make test`): no symbol of a module, a vector
component or an underscored name may break the LaTeX."""

import json
import shutil
import subprocess
from pathlib import Path

import bondstudio as bs

ROOT = Path(__file__).resolve().parent.parent
KATEX = ROOT / "frontend" / "node_modules" / "katex"

RENDER = """
const katex = require(process.argv[1]);
const items = JSON.parse(require("fs").readFileSync(0, "utf8"));
const bad = [];
for (const [where, tex] of items) {
  try { katex.renderToString(tex, { throwOnError: true }); } catch (e) { bad.push([where, tex, e.message]); }
}
console.log(JSON.stringify(bad));
"""


def test_every_library_equation_renders_in_katex():
    assert shutil.which("node"), "node is needed (see README)"
    assert KATEX.is_dir(), "run `make test` (or `npm ci` in frontend/) to install KaTeX"
    items = []
    for path in sorted((ROOT / "models").glob("*.json")):
        equations, definitions = bs.analyze(bs.load_document(path)).system.latex
        for e in equations + definitions:
            items.append([f"{path.stem}: {e.get('state') or e.get('name')}", e["latex"]])
            items += [[f"{path.stem}: term", t["latex"]] for t in e.get("terms", [])]
    assert len(items) > 300
    out = subprocess.run(
        ["node", "-e", RENDER, str(KATEX)],
        input=json.dumps(items),
        capture_output=True,
        text=True,
        check=True,
        timeout=120,
    )
    assert json.loads(out.stdout) == []
