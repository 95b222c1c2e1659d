"""The analysis pipeline, one stage a module: flatten (modules expanded) -> graph -> causality (SCAP) -> equations -> compiler; ``analysis`` runs them and caches the result per topology."""
