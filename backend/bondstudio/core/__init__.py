"""Leaf helpers every stage uses: diagnostics (the one shape of a problem) and the safe expression language."""
