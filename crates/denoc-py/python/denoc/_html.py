"""HTML tables for Jupyter (``_repr_html_``); every string is escaped."""

from __future__ import annotations

import html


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
