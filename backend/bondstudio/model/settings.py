"""The simulation settings of a model and of a run: the names of the integrators.

The integrators themselves (their ``solve`` and capabilities) are the registry of
:mod:`bondstudio.solving.integrators`, a stage above the document; it is checked at import
against these names, so that the document, the API's schema and the registry list the same ones.
"""

from __future__ import annotations

from typing import Literal, get_args

#: The registered integrators, in the registry's order (the first is the default).
IntegratorName = Literal["LSODA", "Radau", "BDF", "RK45", "DOP853"]
INTEGRATOR_NAMES: tuple[str, ...] = get_args(IntegratorName)
