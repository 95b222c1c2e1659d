"""The model library: read-only model documents, one JSON file each, in a folder.

A model's name is its file name without ``.json`` (``string_tube_unlike``). Files are read and
validated when first asked for and again only when they change on disk.
"""

from __future__ import annotations

import logging
import re
import threading
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bondstudio.core.diagnostics import ModelError
from bondstudio.model import ModelDocument, load_document
from bondstudio.model.sketch import graph_sketch
from bondstudio.store.base import NotFound

log = logging.getLogger("bondstudio.library")

NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]{0,127}$")


@dataclass(frozen=True)
class LibraryModel:
    """One model of the library, as listed."""

    name: str
    title: str
    description: str
    elements: int
    bonds: int
    parameters: int
    #: Where its elements sit and which bonds join them, for a small picture (model/sketch.py).
    sketch: dict[str, Any] = field(default_factory=dict)


class ModelLibrary:
    """The model documents in ``folder`` (which need not exist: then the library is empty)."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)
        self._cache: dict[Path, tuple[float, int, ModelDocument | None]] = {}
        self._lock = threading.Lock()

    def _load(self, path: Path) -> ModelDocument | None:
        try:
            st = path.stat()
        except OSError:
            return None
        key = (st.st_mtime, st.st_size)
        with self._lock:
            hit = self._cache.get(path)
        if hit is not None and hit[:2] == key:
            return hit[2]
        try:
            doc: ModelDocument | None = load_document(path)
        except ModelError as exc:
            log.warning("library model %s is invalid and is left out: %s", path.name, exc)
            doc = None
        with self._lock:
            self._cache[path] = (key[0], key[1], doc)
        return doc

    def names(self) -> list[str]:
        """Names of the valid models, sorted."""
        return [m.name for m in self.list()]

    def list(self) -> list[LibraryModel]:
        """Every valid model of the library, sorted by name (invalid files are logged, left out)."""
        if not self.folder.is_dir():
            return []
        out = []
        for path in sorted(self.folder.glob("*.json")):
            if not NAME.match(path.stem):
                continue
            doc = self._load(path)
            if doc is None:
                continue
            out.append(
                LibraryModel(
                    name=path.stem,
                    title=doc.name,
                    description=doc.description,
                    elements=len(doc.elements),
                    bonds=len(doc.bonds),
                    parameters=len(doc.parameters),
                    sketch=graph_sketch(doc.to_json_dict()),
                )
            )
        return out

    def get(self, name: str) -> ModelDocument:
        """The document of the model ``name``; raises NotFound naming the known models."""
        doc = None
        if NAME.match(name) and self.folder.is_dir():
            path = self.folder / f"{name}.json"
            if path.parent == self.folder:
                doc = self._load(path)
        if doc is None:
            known = ", ".join(self.names()) or "none"
            raise NotFound(f"no library model {name!r}", field="name", hint=f"library models: {known}")
        return doc
