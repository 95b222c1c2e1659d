"""The ``bondstudio`` command line (``bondstudio.cli.main``)."""

from bondstudio.cli.main import main

__all__ = ["main"]
