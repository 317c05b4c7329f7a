"""Plain-text formatting shared by the results' ``summary()`` and the CLI tables.

One number format (:func:`fmt`: 5 significant digits, ``–`` for None/NaN) and one aligned
table (:func:`text_table`: first column left-aligned, the others right-aligned, a dashed rule
under the headers), so a result's ``summary()`` and the command that prints it read the same.
"""

from __future__ import annotations

import math


def fmt(value, unit: str = "", digits: int = 5) -> str:
    """Format a number for human tables: 4-5 significant digits, '–' for None/NaN."""
    if value is None:
        return "–"
    if isinstance(value, float) and not math.isfinite(value):
        return "inf" if value == math.inf else "–"
    if isinstance(value, (int,)) and not isinstance(value, bool):
        return f"{value} {unit}".strip()
    return f"{value:.{digits}g} {unit}".strip()


def text_table(rows, headers=None, *, key_column: bool = True) -> str:
    """An aligned plain-text table (lines joined by newlines; '' for no rows); ``rows`` are
    sequences of already formatted cells.  ``key_column=False`` leaves out the first column
    (a channel name when there is only one channel)."""
    rows = [[str(c) for c in r][0 if key_column else 1:] for r in rows]
    headers = headers if key_column or not headers else headers[1:]
    if headers:
        rows = [list(map(str, headers))] + rows
    if not rows:
        return ""
    widths = [max(len(r[i]) for r in rows if i < len(r)) for i in range(max(map(len, rows)))]
    lines = []
    for j, r in enumerate(rows):
        lines.append("  ".join(c.ljust(widths[i]) if i == 0 else c.rjust(widths[i]) for i, c in enumerate(r)).rstrip())
        if headers and j == 0:
            lines.append("  ".join("-" * w for w in widths))
    return "\n".join(lines)
