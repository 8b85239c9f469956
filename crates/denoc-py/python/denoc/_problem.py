"""A problem found in a model (``Robot.check()``, ``Robot.warnings``, ``ModelError.problems``)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Problem:
    """One problem of a model, as ``denoc check`` prints it.

    ``severity`` is ``"error"`` (the model is refused) or ``"warning"`` (it is used anyway);
    ``kind`` is ``"link"``, ``"joint"`` or ``"model"``; ``name`` the link's, joint's or model's
    name; ``field`` the field at fault (``mass``, ``inertia``, ``com``, ``axis``, ...);
    ``message`` what is wrong.
    """

    severity: str
    kind: str
    name: str
    field: str
    message: str

    def __str__(self) -> str:
        return f"{self.severity}: {self.kind} '{self.name}', field {self.field}: {self.message}"
