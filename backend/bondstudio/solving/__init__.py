"""Solving: the integrators and ``simulate`` (compiled system + parameter values + settings -> a Result)."""
