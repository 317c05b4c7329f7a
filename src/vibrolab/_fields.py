"""Shared builders of read-only properties (one copy of each idea, issue 23).

* :func:`stored` — a parameter kept in a private slot, exposed read-only with its docstring.
* :func:`in_hz` — the same quantity as another property in rad/s, divided by 2π (Hz); None
  stays None (a damped frequency that does not exist).
"""

from __future__ import annotations

import math


def stored(attr: str, doc: str) -> property:
    """A read-only property returning ``self.<attr>``."""
    return property(lambda self: getattr(self, attr), doc=doc)


def in_hz(angular_property: str, doc: str) -> property:
    """A read-only property: ``self.<angular_property>`` (rad/s) / 2π in Hz, or None where it is None."""

    def get(self):
        w = getattr(self, angular_property)
        return None if w is None else w / (2.0 * math.pi)

    return property(get, doc=doc)
