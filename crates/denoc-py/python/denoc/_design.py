"""The parts of a :class:`denoc.Design`: why a target is infeasible and what can be had instead."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional


@dataclass(frozen=True)
class Reason:
    """Why a redesign target cannot be met.

    ``kind`` names the reason (``"parallel_axes"``, ``"forced_degenerate"``,
    ``"still_varying"``, ``"blocked"``, ...); ``text`` says it for people; ``data`` holds its
    fields as ``Design.to_dict()["reasons"]`` does (joints and links numbered from 1; for
    ``Design.reason``, the list of every reason).
    """

    kind: str
    text: str
    data: Any = None

    def __str__(self) -> str:
        return self.text


@dataclass(frozen=True)
class Alternative:
    """What can be had instead of an infeasible target.

    ``kind``: ``"free_mode"``, ``"coordinate_change"``, ``"no_constant_gim"``, ``"lumped"``,
    ``"near_constant"`` or ``"nearest"``; ``text``: its summary; ``options``: the ``denoc simplify`` flags that ask
    for it (``None`` when it is no other request); ``kwargs``: the same as keyword arguments
    of :func:`denoc.simplify` (``denoc.simplify(arm, **alt.kwargs)`` builds that design), or
    ``None``; ``data``: its entry of ``Design.to_dict()["alternatives"]``. ``robot`` is
    ``None``: the library reports an alternative without building its arm.
    """

    kind: str
    text: str
    options: Optional[str] = None
    kwargs: Optional[dict[str, Any]] = None
    data: Any = None
    robot: Any = None

    def __str__(self) -> str:
        return self.text
