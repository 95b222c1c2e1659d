"""viser's page, served with no inline script: its bundle split into files under ``/viser/_bs/``.

viser 1.1.1 ships its client as one self-extracting ``client/build/index.html`` (818 kB): an
*inline* loader script that gunzips a zstd decoder (WebAssembly, 54 kB), decodes the page's
``data-p`` attribute (base-88 text of one zstd frame: the CSS, 146 kB, then the JS, 2.5 MB),
and inserts both as an inline ``<style>`` and an inline ``<script type="module">``. A
Content-Security-Policy without ``'unsafe-inline'`` would block all of it, and with it a script
hidden in user text would run. So the app unpacks the page once, here, and serves:

- ``/viser/`` (and ``/viser/index.html``): viser's ``<head>`` without the loader, then
  ``<link rel=stylesheet href=_bs/client.css>``, ``<link rel=stylesheet href=_bs/bondstudio.css>``
  (:data:`PAGE_CSS`: viser's notices kept off its control panel), ``<script src=_bs/session.js>``
  (reads ``?session=`` and friends, see :data:`SESSION_JS`) and ``<script src=_bs/boot.js>``;
- ``_bs/boot.js`` (:data:`BOOT_JS`): compiles ``_bs/zstd.wasm`` and publishes it as
  ``globalThis.__viserZstdWasm`` (viser's ``src/zstd.ts`` takes its WebSocket decoders from
  there, as from its own loader), then adds the module script ``_bs/client.js``;
- ``_bs/client.js``, ``_bs/client.css``, ``_bs/zstd.wasm``: the unpacked bundle, byte for byte
  but for one change (:func:`lazy_splat_sorter`): the Gaussian-splat sorter, an embind
  WebAssembly module that viser starts when its bundle loads, is started when a splat is first
  drawn instead (never, here). embind builds its glue with ``Function(...)``, which the policy
  refuses (no ``'unsafe-eval'``): started eagerly, it was the page's one CSP violation.

What the bundled client needs (read from its code and checked in headless Chromium with
:data:`POLICY`: the view draws and the console shows no violation), and so the policy allows:

- ``script-src 'self' 'wasm-unsafe-eval'``: the zstd decoder is WebAssembly. No ``'unsafe-eval'``:
  the bundle's only ``Function(...)`` calls are in the splat sorter (see above; splats are
  never drawn here) and viser's ``RunJavascriptMessage``, which the app never sends;
- ``worker-src 'self' blob:``: the WebSocket client and the splat sorter are module workers made
  from ``Blob`` URLs (with a ``data:`` fallback that the policy refuses and the browser never
  needs);
- ``style-src 'self' 'unsafe-inline'``: Mantine writes ``<style>`` elements (its CSS variables)
  and React sets ``style`` attributes; styles cannot run script;
- ``img-src``/``font-src``/``connect-src`` ``'self' data: blob:``: its icon, fonts and
  textures are inlined ``data:`` URLs (three.js loads some with ``fetch``), downloads and images
  are ``blob:`` URLs; the WebSocket goes to the page's own origin (``'self'`` matches ``ws:``
  to it in current browsers; the router adds ``ws://host`` and ``wss://host`` for older ones);
- ``frame-src 'none'``, ``object-src 'none'``, ``base-uri 'none'``, ``form-action 'none'``,
  ``frame-ancestors 'self'`` (only the editor may frame it).
"""

from __future__ import annotations

import functools
import gzip
import hashlib
import json
import logging
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bondstudio.viewer.service import MODEL_KEY, PANEL_KEY, SESSION_KEY

log = logging.getLogger("bondstudio.viewer")

#: viser's base-88 alphabet: printable ASCII except ``" & < > ' `` and the backquote.
B88_ALPHABET = "".join(chr(c) for c in range(0x21, 0x7F) if chr(c) not in "\"&<>'`")

#: Where the unpacked files are served, below ``/viser/``.
ASSET_DIR = "_bs"

POLICY = "; ".join(
    [
        "default-src 'self'",
        "script-src 'self' 'wasm-unsafe-eval'",
        "style-src 'self' 'unsafe-inline'",
        "img-src 'self' data: blob:",
        "font-src 'self' data:",
        "connect-src 'self' data: blob:{ws}",
        "worker-src 'self' blob:",
        "frame-src 'none'",
        "object-src 'none'",
        "base-uri 'none'",
        "form-action 'none'",
        "frame-ancestors 'self'",
    ]
)

#: viser's query for its phone layout (Mantine's ``xs`` breakpoint, spaces removed): below 576 px
#: it shows the control panel as a bottom sheet, open, which ``main_panel.minimize()`` does not
#: fold; the editor's 3D panel is often that narrow. With ``?panel=minimized`` the page answers
#: this query "no", so viser keeps its floating panel, which folds to its title bar.
MOBILE_QUERY = "(max-width:36em)"

#: The session (and the library model, and the panel's fold) come from the page's own URL, not
#: from localStorage, which all tabs of an origin share: ``viser-user:<key>`` items are answered
#: from ``?session=``, ``?model=`` (both also stored) and ``?panel=`` (this page's alone; ``minimized``
#: also keeps viser's floating panel at any width, see :data:`MOBILE_QUERY`).
SESSION_JS = (
    "(function(){try{"
    "var q=new URLSearchParams(location.search),ok=/^[A-Za-z0-9_-]{1,64}$/,a={};"
    f"[['session','viser-user:{SESSION_KEY}',1],['model','viser-user:{MODEL_KEY}',1],['panel','viser-user:{PANEL_KEY}',0]]"
    ".forEach(function(p){var v=q.get(p[0]);"
    "if(v&&ok.test(v)){a[p[1]]=v;if(p[2]){try{localStorage.setItem(p[1],v)}catch(e){}}}else if(!p[2]){a[p[1]]=null}});"
    "var g=Storage.prototype.getItem;"
    "Storage.prototype.getItem=function(n){return(this===window.localStorage&&a.hasOwnProperty(n))?a[n]:g.call(this,n)};"
    # a folded panel: the floating one at any width (see MOBILE_QUERY)
    "if(q.get('panel')==='minimized'){document.documentElement.classList.add('bs-embedded')}"
    "if(q.get('panel')==='minimized'&&window.matchMedia){var mm=window.matchMedia.bind(window),no=function(){};"
    "window.matchMedia=function(s){if(String(s).replace(/\\s+/g,'')==='"
    + MOBILE_QUERY
    + "'){return{matches:false,media:String(s),onchange:null,addListener:no,removeListener:no,"
    "addEventListener:no,removeEventListener:no,dispatchEvent:function(){return false}}}return mm(s)}}"
    "}catch(e){}})();\n"
)

#: viser's notices ("Software WebGL rendering detected", "WebGL unavailable", ...) open at the top
#: left, 20em wide, above everything: in the editor's narrow 3D panel they covered the control
#: panel's title bar and controls. Here they sit at the bottom left, no wider than the view, under
#: the control panel (a floating Mantine Paper at z-index 10), still over the 3D canvas; in a page
#: embedded with ``?panel=minimized`` (class ``bs-embedded``) they show their title only.
PAGE_CSS = (
    ".mantine-Notifications-root{top:auto!important;bottom:.75em!important;left:.75em!important;"
    "width:min(20em,calc(100% - 1.5em))!important;z-index:5!important}\n"
    ".bs-embedded .mantine-Notification-description{display:none}\n"
)

#: Publishes the zstd decoder as viser's own loader does, then starts the client.
BOOT_JS = (
    "(function(){var v=document.currentScript.dataset.v;"
    f"WebAssembly.compileStreaming(fetch('{ASSET_DIR}/zstd.wasm?v='+v)).then(function(m){{"
    "globalThis.__viserZstdWasm=m;"
    "var run=function(){var s=document.createElement('script');s.type='module';"
    f"s.src='{ASSET_DIR}/client.js?v='+v;document.head.appendChild(s);}};"
    # as viser's loader: the module runs once <div id=root> is parsed
    "if(document.readyState==='loading'){document.addEventListener('DOMContentLoaded',run)}else{run()}"
    "}).catch(function(e){console.error('3D view: cannot start viser',e)});})();\n"
)


#: viser 1.1.1 starts its splat sorter at load: ``X=fetch(W).then(e=>e.arrayBuffer()).then(e=>F({wasmBinary:e}));``
_EAGER_SORTER = re.compile(
    r"(\w+)=fetch\((\w+)\)\.then\(e=>e\.arrayBuffer\(\)\)\.then\(e=>(\w+)\(\{wasmBinary:e\}\)\);"
)


def lazy_splat_sorter(js: str) -> str:
    """The bundle with its splat sorter started on first use (its only user does ``await X``):
    ``X`` becomes a thenable that fetches and instantiates the module the first time it is
    awaited. Unchanged (with a warning) if the bundle has no such line: a different viser."""
    found = _EAGER_SORTER.findall(js)
    if len(found) != 1:
        log.warning("3D view: viser's splat sorter not found in its bundle; the page may log a CSP violation")
        return js
    return _EAGER_SORTER.sub(
        lambda m: (
            f"{m[1]}={{then(a,b){{return(this.p??=fetch({m[2]}).then(e=>e.arrayBuffer())"
            f".then(e=>{m[3]}({{wasmBinary:e}}))).then(a,b)}}}};"
        ),
        js,
    )


@dataclass(frozen=True)
class Asset:
    body: bytes
    media_type: str
    gzipped: bytes | None = None


def _b88_decode(text: str) -> bytes:
    """viser's base-88 (4 bytes in 5 characters, big-endian; a last group of k chars is k-1 bytes)."""
    lut = np.zeros(128, dtype=np.uint64)
    lut[[ord(c) for c in B88_ALPHABET]] = np.arange(88, dtype=np.uint64)
    codes = lut[np.frombuffer(text.encode("ascii"), dtype=np.uint8)]
    whole = len(codes) // 5 * 5
    groups = codes[:whole].reshape(-1, 5) @ (88 ** np.arange(4, -1, -1, dtype=np.uint64))
    out = groups.astype(">u4").tobytes()
    rest = codes[whole:]
    if len(rest):
        v = 0
        for c in rest:
            v = v * 88 + int(c)
        out += v.to_bytes(len(rest) - 1, "big")
    return out


def viser_index() -> Path:
    import viser

    return Path(viser.__file__).parent / "client" / "build" / "index.html"


@functools.lru_cache(maxsize=1)
def assets() -> dict[str, Asset]:
    """The page and its files, by path below ``/viser/`` (``""`` is the page), unpacked once."""
    import zstandard

    html = viser_index().read_text(encoding="utf-8")
    loader = re.search(r'<script data-p="([^"]*)" data-ss="(\d+)" data-cs="(\d+)">(.*?)</script>', html, re.S)
    if loader is None:
        raise RuntimeError(f"viser's page {viser_index()} has no loader script: was viser upgraded?")
    payload, css_len, js_len, code = loader.group(1), int(loader.group(2)), int(loader.group(3)), loader.group(4)
    both = zstandard.ZstdDecompressor().decompress(_b88_decode(payload), max_output_size=css_len + js_len)
    wasm_text = re.search(r'const gzWasm=("(?:[^"\\]|\\.)*")', code)
    if wasm_text is None:
        raise RuntimeError("viser's loader has no zstd decoder: was viser upgraded?")
    wasm = gzip.decompress(_b88_decode(json.loads(wasm_text.group(1))))
    files = {
        "client.css": Asset(both[:css_len], "text/css; charset=utf-8"),
        "client.js": Asset(
            lazy_splat_sorter(both[css_len:].decode("utf-8")).encode("utf-8"), "text/javascript; charset=utf-8"
        ),
        "zstd.wasm": Asset(wasm, "application/wasm"),
        "bondstudio.css": Asset(PAGE_CSS.encode(), "text/css; charset=utf-8"),
        "session.js": Asset(SESSION_JS.encode(), "text/javascript; charset=utf-8"),
        "boot.js": Asset(BOOT_JS.encode(), "text/javascript; charset=utf-8"),
    }
    version = hashlib.sha256(b"".join(a.body for a in files.values())).hexdigest()[:16]
    tags = (
        f'<link rel="stylesheet" href="{ASSET_DIR}/client.css?v={version}">'
        f'<link rel="stylesheet" href="{ASSET_DIR}/bondstudio.css?v={version}">'
        f'<script src="{ASSET_DIR}/session.js?v={version}"></script>'
        f'<script src="{ASSET_DIR}/boot.js?v={version}" data-v="{version}"></script>'
    )
    page = html[: loader.start()] + tags + html[loader.end() :]
    out = {
        f"{ASSET_DIR}/{name}": Asset(a.body, a.media_type, gzip.compress(a.body, 6) if len(a.body) > 10_000 else None)
        for name, a in files.items()
    }
    out[""] = Asset(page.encode("utf-8"), "text/html; charset=utf-8")
    out["index.html"] = out[""]
    return out


def version() -> str:
    """The tag (hash of the unpacked files) in the page's asset URLs: ``?v=`` names this build."""
    m = re.search(rb"\?v=([0-9a-f]{16})", assets()[""].body)
    assert m is not None
    return m.group(1).decode()


def policy(host: str | None) -> str:
    """The page's Content-Security-Policy; ``host`` (an allowed Host header) adds its ws: origins."""
    ws = f" ws://{host} wss://{host}" if host and re.fullmatch(r"[A-Za-z0-9.:\[\]-]{1,255}", host) else ""
    return POLICY.format(ws=ws)


__all__ = [
    "ASSET_DIR",
    "Asset",
    "BOOT_JS",
    "PAGE_CSS",
    "POLICY",
    "SESSION_JS",
    "assets",
    "policy",
    "version",
    "viser_index",
]
