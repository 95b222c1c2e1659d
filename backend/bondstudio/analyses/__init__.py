"""Analyses on top of simulation: the power view, parameter studies, classroom checks."""
