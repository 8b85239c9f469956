"""HTML tables for Jupyter (the ``_repr_html_`` of denoc's result objects).

Every string is escaped with :func:`html.escape`: names come from model files.
"""

from __future__ import annotations

import html
from typing import Sequence


def table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """An HTML ``<table>`` with one header row and the given rows (cells as text)."""
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in row) + "</tr>" for row in rows
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def simulation_html(title: str, header: Sequence[str], rows: Sequence[Sequence[str]],
                    notes: Sequence[str]) -> str:
    """A :class:`denoc.Simulation`: a title, its metrics table, then one line per note."""
    lines = "".join(f"<p>{html.escape(n)}</p>" for n in notes)
    return f"<div><p><b>{html.escape(title)}</b></p>{table(header, rows)}{lines}</div>"
