"""Analysis: document -> graph -> causality -> equations -> compiled system, cached by topology.

``analyze`` never raises for a faulty model: it returns what it could derive (the strokes that
could be placed, the diagnostics) so that the editor can show causality while a graph is still
being drawn. Two documents that differ only in parameter values, names, descriptions, layout or
plots share one analysis, which is what makes re-simulating after a slider pull cheap.

Every stage checks the deadline of the work in progress (``bondstudio.core.budget``): an analysis
stopped past its budget, or because its client has gone, raises ``WorkStopped`` and is not
cached (it says nothing about the model).
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import orjson

from bondstudio.core.budget import checkpoint
from bondstudio.core.collector import collector_paused
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.model.datasets import Dataset
from bondstudio.model.document import ModelDocument
from bondstudio.pipeline.causality import CausalGraph, assign_causality
from bondstudio.pipeline.compiler import CompiledSystem, compile_system
from bondstudio.pipeline.equations import EquationSystem, derive_equations
from bondstudio.pipeline.flatten import Flattening, flatten, needs_flattening
from bondstudio.pipeline.graph import Graph, build_graph
from bondstudio.pipeline.sized_cache import SizedCache
from bondstudio.pipeline.units import check_units
from bondstudio.settings import PREFIX, Settings


@dataclass
class Analysis:
    """Everything derived from a model's topology."""

    topology: str
    graph: Graph | None = None
    causal: CausalGraph | None = None
    system: EquationSystem | None = None
    compiled: CompiledSystem | None = None
    diagnostics: list[Diagnostic] = field(default_factory=list)
    #: How modules and vector bonds were expanded into the scalar graph the other stages read.
    flattening: Flattening | None = None

    @property
    def ok(self) -> bool:
        """True when the model can be simulated."""
        return self.compiled is not None and not self.errors

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity == "error"]

    def raise_for_errors(self) -> None:
        if not self.ok:
            raise ModelError(self.errors or [Diagnostic("not-analysable", "the model could not be analysed")])

    def simulable(self) -> tuple[Graph, EquationSystem, CompiledSystem]:
        """The graph, equations and compiled system of a model that can be simulated; raises
        ModelError, as :meth:`raise_for_errors`, for one that cannot."""
        self.raise_for_errors()
        graph, system, compiled = self.graph, self.system, self.compiled
        if graph is None or system is None or compiled is None:  # a compiled system has the other two
            raise ModelError([Diagnostic("not-analysable", "the model could not be analysed")])
        return graph, system, compiled

    @property
    def causality(self) -> dict[str, str]:
        """Bond id -> the end bearing the causal stroke (``from`` or ``to``), where one is placed."""
        if self.causal is None:
            return {}
        out = {b: s for b, s in self.causal.strokes.items() if s is not None}
        if self.flattening is not None:
            for vector, parts in self.flattening.vector_bonds.items():
                strokes = {out.get(p) for p in parts}
                stroke = strokes.pop() if len(strokes) == 1 else None  # all its parts alike
                if stroke is not None:
                    out[vector] = stroke
        return out

    def to_dict(self, latex: bool = True) -> dict[str, Any]:
        """JSON data for the API and the CLI."""
        out: dict[str, Any] = {
            "ok": self.ok,
            "causality": self.causality,
            "storage": dict(self.causal.storage) if self.causal else {},
            "steps": [s.to_dict() for s in self.causal.steps] if self.causal else [],
            "states": [s.to_dict() for s in self.system.states] if self.system else [],
            "equations": [],
            "definitions": [],
            "diagnostics": [d.to_dict() for d in self.diagnostics],
        }
        if self.system is not None and latex:
            out["equations"], out["definitions"] = self.system.latex
        return out


MB = 1_000_000


def _cache_megabytes() -> float:
    """``BONDSTUDIO_ANALYSIS_CACHE_MB`` from the environment (the service sets its own at start,
    see ``configure_cache``); a value that cannot be read is logged and the default kept."""
    name = PREFIX + "ANALYSIS_CACHE_MB"
    try:
        return Settings.from_env({name: os.environ[name]} if name in os.environ else {}).analysis_cache_mb
    except ValueError as exc:
        logging.getLogger(__name__).warning("%s; the analysis cache keeps %s MB", exc, Settings().analysis_cache_mb)
        return Settings().analysis_cache_mb


#: Analyses by topology key, least recently used out first, bounded by their estimated bytes
#: (``entry_bytes``): counted, 128 analyses of large models took a process to 2.9 GB.
_CACHE: SizedCache[Analysis] = SizedCache(int(_cache_megabytes() * MB))


def configure_cache(megabytes: float) -> None:
    """Bound the analysis and flattening caches to ``megabytes`` (each; least recently used out)."""
    _CACHE.max_bytes = int(megabytes * MB)
    _FLAT.max_bytes = int(megabytes * MB)


def cache_bytes() -> int:
    """The estimated bytes the analysis cache holds now."""
    return _CACHE.bytes


# Bytes a cached analysis holds per bond and per assignment, measured with tracemalloc on the
# library models and chains of 10 to 1,000 cells after the editor's and a simulation's use of
# it (a chain of 400 cells: 4.6 MB analysed, 1.5 MB more with its LaTeX, 1.3 MB more after a
# run: the array outputs, the sparse right-hand side, the Jacobian's pattern); see
# bench/cache_memory_bench.py, which prints the estimate against the measure for each.
_ENTRY_BASE = 60_000
_PER_BOND = 1_500
_PER_ASSIGNMENT = 1_600


def entry_bytes(analysis: Analysis) -> int:
    """An estimate of the bytes a cached analysis holds, from the sizes of what it derived
    (no walk of its objects: the estimate costs microseconds, a tracemalloc measure slows the
    analysis several times)."""
    size = _ENTRY_BASE
    if analysis.graph is not None:
        size += _PER_BOND * len(analysis.graph.bonds)
    if analysis.system is not None:
        size += _PER_ASSIGNMENT * len(analysis.system.assignments)
    return size


def topology_key(doc: ModelDocument) -> str:
    """A hash of everything the equations depend on: not parameter numbers, layout or text.

    Data sets count (their samples are bound into the compiled code) by a digest of their
    numbers: printed as JSON, 200,000 of them took 0.3 s a slider pull."""
    data = doc.model_dump(mode="json", by_alias=True, exclude_none=True, exclude={"datasets"})
    data["datasets"] = {name: _digest(dataset) for name, dataset in doc.datasets.items()}
    for key in ("name", "description", "layout", "plots", "simulation"):
        data.pop(key, None)
    # a parameter's number stays out (a slider pull re-uses the analysis), its expression does
    # not: expressions are checked when the graph is built; its unit and the domain are read by
    # the unit check
    data["parameters"] = {
        n: [p["value"] if isinstance(p["value"], str) else None, p.get("unit", "")]
        for n, p in data.get("parameters", {}).items()
    }
    for el in data.get("elements", []):
        el.pop("description", None)  # labels stay: they name junction symbols in the equations
    return hashlib.sha256(_sorted_json(data)).hexdigest()


def _sorted_json(data: dict[str, Any]) -> bytes:
    """``data`` as JSON with sorted keys: orjson's (18 us for the string tube, the standard
    library's 240 us, a tenth of a slider pull's Python); the standard library's for what orjson
    refuses (an integer beyond 64 bits)."""
    try:
        return orjson.dumps(data, option=orjson.OPT_SORT_KEYS)
    except orjson.JSONEncodeError:
        return json.dumps(data, sort_keys=True, separators=(",", ":")).encode()


def _digest(dataset: Dataset) -> str:
    """A data set's samples and rules, hashed as binary floats."""
    h = hashlib.sha256(f"{dataset.interpolation}:{dataset.outside}:".encode())
    h.update(np.asarray(dataset.time, dtype=float).tobytes())
    for column, values in dataset.columns.items():
        h.update(f":{column}:".encode())
        h.update(np.asarray(values.values, dtype=float).tobytes())
    return h.hexdigest()


def analyze(doc: ModelDocument, use_cache: bool = True, energy: bool = False, topology: str | None = None) -> Analysis:
    """Validate the graph, assign causality, derive and compile the equations (cached).

    With ``energy``, the energies through sources, resistors and NCTFs are integrated as states
    (see ``derive_equations``): a separate, cached system. ``topology``: the document's
    ``topology_key`` where the caller keeps it (half a millisecond of model dump a call).
    """
    # the cyclic collector is held off meanwhile: a third of a large analysis went into it
    with collector_paused():
        key = (topology or topology_key(doc)) + ("+energy" if energy else "")
        if use_cache:
            hit = _CACHE.get(key)
            if hit is not None:
                return hit
        analysis = _analyze(doc, key, energy)
    if use_cache:
        _CACHE.put(key, analysis, entry_bytes(analysis))
    return analysis


def _analyze(doc: ModelDocument, key: str, energy: bool = False) -> Analysis:
    result = _derive(doc, key, energy)
    if result.graph is not None:  # unit warnings: the model still runs (see pipeline/units.py)
        result.diagnostics += check_units(result.graph, doc.domain, _origins(result.flattening))
    return result


def _origins(flat: Flattening | None) -> dict[str, str]:
    """Each element of the flattened graph that the document does not have -> the document's
    element it came from (a module instance, a vector element)."""
    out: dict[str, str] = {}
    if flat is not None:
        for outer, inner in [*flat.modules.items(), *flat.vector_elements.items()]:
            out.update({i: outer for i in inner if i != outer})
    return out


def _derive(doc: ModelDocument, key: str, energy: bool = False) -> Analysis:
    result = Analysis(key)
    try:
        result.flattening = flattened(doc)
        result.graph = build_graph(result.flattening.document)
    except ModelError as exc:
        result.diagnostics = exc.diagnostics
        return result
    result.diagnostics = list(result.graph.warnings)
    checkpoint()
    result.causal = assign_causality(result.graph)
    result.diagnostics += result.causal.diagnostics
    if not result.causal.ok:
        return result
    try:
        result.system = derive_equations(result.causal, work=energy)
    except ModelError as exc:
        result.diagnostics += [d for d in exc.diagnostics if d not in result.diagnostics]
        return result
    result.diagnostics = list(result.graph.warnings) + result.system.diagnostics
    checkpoint()
    result.compiled = compile_system(result.system)
    checkpoint()
    return result


#: Flattened documents by a hash of the whole document, bounded as the analyses are.
_FLAT: SizedCache[Flattening] = SizedCache(int(_cache_megabytes() * MB))
_PER_FLAT_PART = 2_000  # bytes per element and bond of a flattened document (measured as above)


def flattened(doc: ModelDocument) -> Flattening:
    """``flatten(doc)``, cached on the whole document (values included): modules are expanded
    once, not at every simulation. A document without modules or vector bonds is its own."""
    if not needs_flattening(doc):
        return Flattening(doc)
    # keyed by a hash: 128 documents at the 5 MB size limit would hold 640 MB of keys
    text = json.dumps(doc.to_json_dict(), sort_keys=True, separators=(",", ":"))
    key = hashlib.sha256(text.encode()).hexdigest()
    hit = _FLAT.get(key)
    if hit is not None:
        return hit
    flat = flatten(doc)
    flat_doc = flat.document
    _FLAT.put(key, flat, _ENTRY_BASE + _PER_FLAT_PART * (len(flat_doc.elements) + len(flat_doc.bonds)))
    return flat


def clear_cache() -> None:
    _CACHE.clear()
    _FLAT.clear()
