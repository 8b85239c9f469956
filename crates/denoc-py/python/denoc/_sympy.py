"""SymPy expressions of analysed elements (``Element.to_sympy``), from the structured form the
native module exports (``Element._structure()``); sympy is imported only when asked for."""

from __future__ import annotations

from typing import Any, Sequence


def _sympy() -> Any:
    try:
        import sympy  # type: ignore[import-untyped, import-not-found, unused-ignore]
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "Element.to_sympy() needs SymPy: pip install sympy (or pip install denoc[sympy])"
        ) from e
    return sympy


def _coefficient(sp: Any, c: Any) -> Any:
    if isinstance(c, (tuple, list)):
        return sp.Rational(int(c[0]), int(c[1]))
    return sp.Float(c, 17)


def _poly(sp: Any, terms: Sequence[Any]) -> Any:
    """Σ coef · Π factor^exp, factors cos(qk), sin(qk), qk and named parameters."""
    out = []
    for coef, factors in terms:
        t = _coefficient(sp, coef)
        for kind, ident, exponent in factors:
            if kind == "param":
                base = sp.Symbol(ident)
            elif kind == "cos":
                base = sp.cos(sp.Symbol(f"q{ident}"))
            elif kind == "sin":
                base = sp.sin(sp.Symbol(f"q{ident}"))
            else:
                base = sp.Symbol(f"q{ident}")
            t = t * base**exponent
        out.append(t)
    return sp.Add(*out)


def _fourier(sp: Any, kinds: Sequence[str], terms: Sequence[Any]) -> Any:
    """Σ coef · Π_prismatic qk^index_k · cos|sin(Σ_revolute index_k qk)."""
    q = [sp.Symbol(f"q{k + 1}") for k in range(len(kinds))]
    out = []
    for coef, index, wave in terms:
        angle = sp.Integer(0)
        t = _coefficient(sp, coef)
        for k, (kind, h) in enumerate(zip(kinds, index)):
            if h == 0:
                continue
            if kind == "prismatic":
                t = t * q[k] ** h
            else:
                angle = angle + h * q[k]
        if angle != 0 or wave == "sin":
            t = t * (sp.sin(angle) if wave == "sin" else sp.cos(angle))
        out.append(t)
    return sp.Add(*out)


def to_sympy(structure: Sequence[Any]) -> Any:
    """The SymPy expression of an ``Element._structure()``."""
    sp = _sympy()
    form = structure[0]
    if form == "poly":
        return _poly(sp, structure[1])
    if form == "fourier":
        return _fourier(sp, structure[1], structure[2])
    raise AssertionError(f"unknown expression form {form!r}")  # the native module makes only these two
