"""The exceptions denoc raises: one hierarchy, one class per kind of failure.

Every exception is a :class:`denoc.Error`; each also derives from the built-in exception a
Python program already catches for that kind of failure (``ValueError`` for bad input,
``OSError`` for files, ``LookupError`` for unknown names). The library's error fields are
attributes, so a program can match on them instead of on the message::

    try:
        denoc.load("arm.urdf")
    except denoc.ModelError as e:
        print(e.file, e.link, e.field)

An infeasible redesign target is not an exception: ``denoc.simplify`` returns a result whose
``feasible`` is ``False``.
"""

from __future__ import annotations

from typing import Any, Optional


class Error(Exception):
    """Base class of every exception denoc raises.

    ``kind`` names the library's error variant (``"Parse"``, ``"InvalidModel"``, ...).
    """

    kind: str = ""

    def __init__(self, message: str, **fields: Any) -> None:
        super().__init__(message)
        self.message = message
        for name, value in fields.items():
            setattr(self, name, value)

    def __reduce__(self) -> tuple[Any, ...]:  # exceptions cross process boundaries (multiprocessing)
        fields = {k: v for k, v in self.__dict__.items() if k != "message"}
        return (_rebuild, (type(self), self.message, fields))


def _rebuild(cls: type[Error], message: str, fields: dict[str, Any]) -> Error:
    """Rebuild a pickled exception (see ``Error.__reduce__``)."""
    return cls(message, **fields)


class ModelError(Error, ValueError):
    """A model file or text that cannot be read or is not a valid arm.

    Attributes: ``file`` (path or model name), ``line`` (1-based, or ``None``), ``link`` and
    ``field`` (the first error's link or joint and field, or ``None``), ``problems`` (every
    :class:`denoc.Problem` found, for an invalid model; else empty).
    """

    file: str
    line: Optional[int]
    link: Optional[str]
    field: Optional[str]


class UnknownModelError(ModelError, LookupError):
    """A model name that is neither a file nor a bundled model (``name``, ``available``)."""


class BranchingTreeError(ModelError):
    """A URDF tree that branches: choose the chain with ``tip=`` (``link``, ``tips``)."""


class FileError(Error, OSError):
    """A file that cannot be read (``path``)."""


class OutputError(Error, OSError):
    """A result that cannot be written (``what``, ``reason``)."""


class InputError(Error, ValueError):
    """A bad argument: wrong shape or length, a non-finite number, an unknown name.

    Attributes depend on the failure: ``what`` (the argument), ``expected`` and ``found``
    (lengths or shapes), ``index`` and ``value`` (a non-finite entry).
    """


class OptionError(InputError):
    """An option with a value it cannot take (``what``, ``value``, ``reason``)."""


class UnknownSymbolError(InputError, KeyError):
    """A symbol name the model does not have (``name``, ``known``)."""

    def __str__(self) -> str:  # KeyError would print the repr of the message
        return self.message


class OutOfRangeError(InputError, IndexError):
    """A joint, link or element index that does not exist (``what``, ``index``, ``count``)."""


class ConflictError(InputError):
    """Options or inputs that contradict each other (``what``, ``reason``)."""


class TooLargeError(Error):
    """A job refused before it starts because of its size (``what``, ``size``, ``limit``,
    ``unit``, ``hint``)."""


class SingularInertiaError(Error, ArithmeticError):
    """A GIM that is not positive definite at the state given (``joint``, ``pivot``,
    ``value``): forward dynamics is undefined there."""


class NotPhysicalError(Error, ValueError):
    """Mass properties that no body can have (``what``, ``reason``)."""


class DegreeError(Error, ValueError):
    """A design whose chosen parameters enter a condition non-linearly (``term``,
    ``degree``, ``needed``)."""


class SimulationError(Error):
    """A simulation that stopped before its end (``time`` in s, ``cause``)."""


__all__ = [
    "Error",
    "ModelError",
    "UnknownModelError",
    "BranchingTreeError",
    "FileError",
    "OutputError",
    "InputError",
    "OptionError",
    "UnknownSymbolError",
    "OutOfRangeError",
    "ConflictError",
    "TooLargeError",
    "SingularInertiaError",
    "NotPhysicalError",
    "DegreeError",
    "SimulationError",
]
