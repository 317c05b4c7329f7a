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


# ------------------------------------------------------------------------------ to_dict from a mapping
def json_dict(obj, keys) -> dict:
    """``{json key: value}`` in the order of ``keys``, a mapping of unit-suffixed JSON keys to an
    attribute name of ``obj`` or to a function of ``obj`` (a derived value, a constant)."""
    return {k: (getattr(obj, v) if isinstance(v, str) else v(obj)) for k, v in keys.items()}


def hz(attr: str):
    """A derived JSON value: ``obj.<attr>`` (rad/s) / 2π, in Hz."""
    return lambda obj: getattr(obj, attr) / (2 * math.pi)


def constant(value):
    """A JSON value that is the same for every instance (e.g. the kind of excitation)."""
    return lambda obj: value


class KeyedDict:
    """Mixin for result dataclasses: ``to_dict()`` is :func:`json_dict` over the class's
    ``JSON_KEYS`` (JSON key → attribute name or function), so a result declares its keys once."""

    JSON_KEYS: dict = {}

    def to_dict(self) -> dict:
        return json_dict(self, self.JSON_KEYS)
