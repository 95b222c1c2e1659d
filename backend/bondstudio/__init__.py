"""BondStudio: bond-graph modelling, causality, state equations and simulation.

The Python API for scripts::

    import bondstudio as bs

    doc = bs.load_document("models/string_tube_unlike.json")
    analysis = bs.analyze(doc)            # causality, equations, diagnostics (cached by topology)
    result = bs.simulate(doc, parameters={"Ks1": 2e5}, t_end=2.0, points=401)
    result.t, result["F1"], result["thetaA"]   # numpy arrays by name
    bs.power_balance(result)              # input, external, stored, dissipated power, residual

The package is grouped by stage (see the README's map of the house): ``core`` (diagnostics,
expressions), ``model`` (the document), ``elements`` (the element library), ``pipeline``
(flatten, graph, causality, equations, compiler), ``solving`` (simulate), ``analyses`` (power,
studies, classroom), ``services``, ``store``, ``viewer``, ``api``, ``cli``. This module only
gathers the names a script needs.
"""

from bondstudio.analyses.power import energy_balance, power_balance
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.model import ModelDocument, load_document, parse_document
from bondstudio.pipeline.analysis import Analysis, analyze
from bondstudio.solving.simulate import INTEGRATORS, Result, SimulationError, SimulationTimeout, simulate

__all__ = [
    "INTEGRATORS",
    "Analysis",
    "Diagnostic",
    "ModelDocument",
    "ModelError",
    "Result",
    "SimulationError",
    "SimulationTimeout",
    "analyze",
    "energy_balance",
    "load_document",
    "parse_document",
    "power_balance",
    "simulate",
]
