"""HTML tables for Jupyter (the ``_repr_html_`` of denoc's result objects).

Every string is escaped with :func:`html.escape` (names come from model files); numbers are
shown with 6 significant digits.
"""

from __future__ import annotations

import html
from typing import Any, Iterable, Mapping, Optional, Sequence


def cell(value: Any) -> str:
    """One table cell's text, escaped: a list of texts one per line, a list of numbers as a
    tuple, ``None`` empty."""
    if value is None:
        return ""
    if isinstance(value, float):
        return html.escape(f"{value:.6g}")
    if isinstance(value, (list, tuple)):
        if all(isinstance(x, str) for x in value):
            return "<br>".join(html.escape(x) for x in value)
        return html.escape("(" + ", ".join(f"{x:.6g}" if isinstance(x, float) else str(x) for x in value) + ")")
    return html.escape(str(value))


def table(headers: Sequence[str], rows: Iterable[Sequence[Any]], caption: str = "") -> str:
    """An HTML table with a header row and an optional caption."""
    head = "".join(f"<th>{html.escape(h)}</th>" for h in headers)
    body = "".join("<tr>" + "".join(f"<td>{cell(v)}</td>" for v in row) + "</tr>" for row in rows)
    cap = f"<caption>{html.escape(caption)}</caption>" if caption else ""
    return f"<table>{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def simulation_html(title: str, header: Sequence[str], rows: Sequence[Sequence[str]],
                    notes: Sequence[str]) -> str:
    """A :class:`denoc.Simulation`: a title, its metrics table, then one line per note."""
    lines = "".join(f"<p>{html.escape(n)}</p>" for n in notes)
    return f"<div><p><b>{html.escape(title)}</b></p>{table(header, rows)}{lines}</div>"


def robot_html(robot: Any) -> str:
    """A :class:`denoc.Robot`: one row per joint with its limits and the mass of its link."""
    limits, masses = robot.limits, robot.masses
    rows = [
        (k + 1, name, kind, float(limits["lower"][k]), float(limits["upper"][k]), link, float(masses[k]))
        for k, (name, kind, link) in enumerate(zip(robot.joint_names, robot.joint_types, robot.link_names))
    ]
    headers = ["#", "joint", "type", "lower", "upper", "link", "mass (kg)"]
    caption = f"{robot.name}: {robot.dof} joints, {robot.total_mass:.6g} kg, from {robot.source}"
    return table(headers, rows, caption)


ANALYSIS_COLUMNS = ("element", "kind", "joints", "amplitude", "expression", "conditions")


def analysis_table(title: Optional[str], rows: Iterable[Mapping[str, Any]]) -> str:
    """An analysis as a table: one row per element (dicts with the keys of ANALYSIS_COLUMNS)."""
    body = []
    for r in rows:
        cells = dict(r)
        cells["joints"] = ", ".join(f"q{j}" for j in cells.get("joints", []))
        body.append([cells.get(c) for c in ANALYSIS_COLUMNS])
    return table(ANALYSIS_COLUMNS, body, "" if title is None else str(title))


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
        alternatives = [(a["kind"], a.get("summary", ""), a.get("options")) for a in d["alternatives"]]
        parts.append(table(["kind", "what", "options"], alternatives, "achievable instead"))
    return "".join(parts)
