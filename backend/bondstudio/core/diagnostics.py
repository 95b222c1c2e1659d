"""Diagnostics: every problem that reaches a user names the element, bond or field at fault."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any, Literal

Severity = Literal["error", "warning", "info"]


@dataclass(frozen=True)
class Diagnostic:
    """One problem found in a model, with what is at fault and what to do about it.

    ``code`` is stable and machine-readable (``causal-conflict``, ``derivative-causality``,
    ``algebraic-loop``, ``bad-expression``, ...); ``message`` is one sentence for people;
    ``hint`` says how to fix it.
    """

    code: str
    message: str
    severity: Severity = "error"
    elements: tuple[str, ...] = ()
    bonds: tuple[str, ...] = ()
    field: str | None = None
    hint: str | None = None

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["elements"] = list(self.elements)
        d["bonds"] = list(self.bonds)
        return d

    def __str__(self) -> str:
        text = self.message
        if self.hint:
            text += f" ({self.hint})"
        return text


@dataclass
class ModelError(Exception):
    """A model that cannot go on to the next stage, with the diagnostics that say why."""

    diagnostics: list[Diagnostic] = field(default_factory=list)

    def __post_init__(self) -> None:
        super().__init__(self.summary())

    def summary(self) -> str:
        return "; ".join(str(d) for d in self.diagnostics if d.severity == "error") or "invalid model"

    def __str__(self) -> str:
        return self.summary()

    def __reduce__(self):
        # Pickled with its diagnostics (not Exception's args, the summary), so that a failed run
        # comes back from a worker process of a study as the error it was.
        return (self.__class__, (self.diagnostics,))


def error(code: str, message: str, **where: Any) -> ModelError:
    """Shorthand: a ModelError holding one error diagnostic."""
    for key in ("elements", "bonds"):
        if key in where:
            where[key] = tuple(where[key])
    return ModelError([Diagnostic(code, message, **where)])
