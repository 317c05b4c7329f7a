"""Registered library models: the decorator the factories use and the table it fills.

The factories (``basic``, ``vehicles``, ...) import this module; the look-ups in
:mod:`._registry` import the factories.  Keeping the two apart leaves no import circle.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass
from typing import Callable


@dataclass(frozen=True)
class Param:
    """A factory parameter: SI default, its dimension (see ``vibrolab.units.DIMENSIONS``,
    or ``"integer"``) and a one-line description."""

    default: float
    dimension: str
    description: str = ""


@dataclass(frozen=True)
class Entry:
    name: str
    factory: Callable[..., dict]
    summary: str
    params: dict[str, Param]
    source: str
    category: str

    @property
    def sketch(self) -> str:
        return inspect.getdoc(self.factory) or ""


REGISTRY: dict[str, Entry] = {}


def model(name: str, summary: str, *, params: dict[str, Param], source: str, category: str = "general"):
    """Register ``factory(**params) -> spec`` under ``name``."""

    def deco(factory):
        sig = inspect.signature(factory)
        missing = set(params) ^ set(sig.parameters)
        if missing:  # pragma: no cover - a programming error caught at import
            raise RuntimeError(f"library model {name!r}: parameters {sorted(missing)} do not match the factory")
        REGISTRY[name] = Entry(name, factory, summary, dict(params), source, category)
        return factory

    return deco


def model_spec(title: str, description: str, *, metadata=None, **sections) -> dict:
    """The dict of a model file (``schema_version = 1``, ``docs/model_files.md``) for a factory.

    ``sections`` (``dofs``, ``bodies``, ``frame``, ``nodes``, ``beams``, ``springs``,
    ``dampers``, ``bases``, ``damping``, ...) are written in the order given, an empty or None one
    left out; ``metadata`` (a dict, copied) always comes last.
    """
    spec = {"schema_version": 1, "name": title, "description": description}
    spec.update((key, value) for key, value in sections.items() if value is not None and len(value))
    spec["metadata"] = dict(metadata or {})
    return spec

