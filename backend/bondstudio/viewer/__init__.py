"""The 3D view (viser)."""
