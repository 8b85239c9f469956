"""HTML tables for Jupyter (``_repr_html_``): every string escaped, numbers in 6 digits."""

from __future__ import annotations

import html
from typing import Any, Iterable, Sequence


def cell(value: Any) -> str:
    """One table cell's text, escaped."""
    if isinstance(value, float):
        return html.escape(f"{value:.6g}")
    if isinstance(value, (list, tuple)):
        return html.escape("(" + ", ".join(f"{x:.6g}" if isinstance(x, float) else str(x) for x in value) + ")")
    return html.escape("" if value is None else str(value))


def table(headers: Sequence[str], rows: Iterable[Sequence[Any]], caption: str = "") -> str:
    """An HTML table with a header row."""
    head = "".join(f"<th>{html.escape(h)}</th>" for h in headers)
    body = "".join("<tr>" + "".join(f"<td>{cell(v)}</td>" for v in row) + "</tr>" for row in rows)
    cap = f"<caption>{html.escape(caption)}</caption>" if caption else ""
    return f"<table>{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def design_html(design: Any) -> str:
    """A :class:`denoc.Design` as tables: the outcome, the changes per link, the alternatives."""
    d = design.to_dict()
    outcome = [("model", d["model"]), ("target", d["target"]), ("feasible", d["feasible"])]
    if d["feasible"]:
        v = d["verification"]
        outcome += [("mode", d["mode"]), ("added mass (kg)", d["added_mass"])]
        outcome += [("GIM variation (relative)", v["max_variation"]), ("verified", v["passed"])]
    else:
        outcome.append(("reason", d["reason"]))
    parts = [table(["", ""], outcome, "denoc.simplify")]
    if d["changes"]:
        rows = [
            (c["link"], c["name"], c["mass_before"], c["mass_after"], c["com_before"], c["com_after"])
            for c in d["changes"]
        ]
        headers = ["link", "name", "mass before (kg)", "mass after (kg)", "com before (m)", "com after (m)"]
        parts.append(table(headers, rows, "changes per link"))
    if d["alternatives"]:
        rows = [(a["kind"], a.get("summary", ""), a.get("options")) for a in d["alternatives"]]
        parts.append(table(["kind", "what", "options"], rows, "achievable instead"))
    return "".join(parts)
