"""The conditions of an analysis (``denoc.analyze``): plain records built by the native module."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, List, Optional


@dataclass(frozen=True)
class Conditions:
    """What the symbolic route found makes something constant or zero.

    ``text`` as the CLI prints it (``d3x = 0 and d3y = 0 (a2, m3 ≠ 0)``, ``always``,
    ``never: <reason>``), ``latex`` the same in LaTeX; ``clauses`` the clauses that must all
    hold, each a list of alternatives (equations as text, one of which must hold);
    ``assumed_nonzero`` the symbols taken as non-zero (link masses, non-zero kinematic
    lengths); ``possible`` False when no values achieve it, then ``reason`` says why.
    """

    text: str
    latex: str = field(repr=False)
    clauses: List[List[str]] = field(default_factory=list)
    assumed_nonzero: List[str] = field(default_factory=list)
    possible: bool = True
    reason: Optional[str] = None

    def __str__(self) -> str:
        return self.text


@dataclass(frozen=True)
class Condition:
    """One entry of ``Analysis.conditions``: its ``target`` (``"i32 constant"``,
    ``"i21 zero"``, ``"constant GIM"``, ...), its ``text``, its ``latex`` (None on the numeric
    route) and ``conditions``: on the symbolic route the full :class:`Conditions` behind the
    text, None on the numeric route (whose conditions are linear equations in the standard
    inertial parameters, one equation per entry).
    """

    target: str
    text: str
    latex: Optional[str] = field(default=None, repr=False)
    conditions: Optional[Conditions] = field(default=None, repr=False)

    def __str__(self) -> str:
        return f"{self.target}: {self.text}"


def _element_of(analysis: Any, part: str, k: int) -> Any:
    """Element ``k`` of an analysis (unpickling a :class:`denoc.Element`): of the lower
    triangle row by row for ``part == "gim"``, of the gravity vector for ``"gravity"``."""
    return (analysis.elements if part == "gim" else analysis.gravity)[k]
