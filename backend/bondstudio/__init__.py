"""BondStudio: bond-graph modelling, causality, state equations and simulation.

The Python API for scripts::

    import bondstudio as bs

    doc = bs.load_document("models/string_tube_unlike.json")
    analysis = bs.analyze(doc)            # causality, equations, diagnostics (cached by topology)
    result = bs.simulate(doc, parameters={"Ks1": 2e5}, t_end=2.0, points=401)
    result.t, result["F1"], result["thetaA"]   # numpy arrays by name
"""

from bondstudio.diagnostics import Diagnostic, ModelError
from bondstudio.engine import Analysis, analyze
from bondstudio.model import ModelDocument, load_document, parse_document
from bondstudio.simulation import INTEGRATORS, Result, SimulationError, SimulationTimeout, simulate

__all__ = [
    "INTEGRATORS", "Analysis", "Diagnostic", "ModelDocument", "ModelError", "Result",
    "SimulationError", "SimulationTimeout", "analyze", "load_document", "parse_document", "simulate",
]
