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


def _cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return html.escape(f"{value:.6g}")
    if isinstance(value, (list, tuple)):
        return "<br>".join(_cell(v) for v in value)
    return html.escape(str(value))


ANALYSIS_COLUMNS = ("element", "kind", "joints", "amplitude", "expression", "conditions")


def analysis_table(title, rows) -> str:
    """An analysis as a table: one row per element (dicts with the keys of ANALYSIS_COLUMNS)."""
    head = "".join(f"<th>{c}</th>" for c in ANALYSIS_COLUMNS)
    body = []
    for r in rows:
        cells = dict(r)
        cells["joints"] = ", ".join(f"q{j}" for j in cells.get("joints", []))
        body.append("<tr>" + "".join(f"<td>{_cell(cells.get(c))}</td>" for c in ANALYSIS_COLUMNS) + "</tr>")
    caption = "" if title is None else f"<caption>{html.escape(str(title))}</caption>"
    return f"<table>{caption}<thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"
