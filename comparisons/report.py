"""Tables and summaries: markdown on screen, CSV/JSON on disk, book-versus-ours entries."""

from __future__ import annotations

import csv
import math
from pathlib import Path


def book_entry(name: str, book: float, ours: float, note: str = "") -> dict:
    """One quantity compared with the book: {name, book, ours, relative_difference[, note]}."""
    rel = (ours - book) / abs(book) if book not in (0, 0.0) and math.isfinite(ours) else float("nan")
    entry = {"name": name, "book": float(book), "ours": float(ours), "relative_difference": rel}
    if note:
        entry["note"] = note
    return entry


def _fmt(v) -> str:
    if isinstance(v, float):
        if v != v:
            return "nan"
        if v == 0 or 1e-3 <= abs(v) < 1e5:
            return f"{v:.6g}"
        return f"{v:.3e}"
    return str(v)


def markdown_table(rows: list[dict], columns: list[str] | None = None) -> str:
    """A markdown table of `rows` (dicts), columns in the given order (default: keys of the first row)."""
    if not rows:
        return "(no rows)"
    columns = columns or list(rows[0])
    lines = ["| " + " | ".join(columns) + " |", "|" + "|".join("---" for _ in columns) + "|"]
    for row in rows:
        lines.append("| " + " | ".join(_fmt(row.get(c, "")) for c in columns) + " |")
    return "\n".join(lines)


def write_csv(path, rows: list[dict]):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    columns = []
    for row in rows:
        columns += [k for k in row if k not in columns]
    with path.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)


def git_revision() -> str:
    """The code version every CSV/JSON row carries."""
    from spam.core.result.provenance import code_version

    return code_version()
