"""The app's parameter units come from the model's public unit function (one table, in
model/parameters.py), not from a private copy or a private import."""

from __future__ import annotations

import ast
from pathlib import Path

from vibrolab.app.compute import parameter_table, parse_overrides
from vibrolab.model.builder import Model
from vibrolab.model.parameters import parameter_unit

APP = Path(__file__).resolve().parents[2] / "src" / "vibrolab" / "app"


def _shaft():
    md = Model("shaft")
    md.add_mass("disc", 2.0)
    md.add_spring("shaft", ("ground", "disc"), 50.0, torsional=True)
    md.add_spring("mount", ("ground", "disc"), 1e4)
    return md.build()


def test_slider_units_are_the_parameter_units():
    s = _shaft()
    rows = {r["name"]: r["unit"] for r in parameter_table(s, s)}
    assert rows["disc.mass"] == "kg"
    assert rows["shaft.stiffness"] == "N*m/rad"  # torsional: the rotational unit
    assert rows["mount.stiffness"] == "N/m"
    assert rows == {name: parameter_unit(s, name) for name in s.parameters}


def test_a_refused_value_names_its_unit():
    s = _shaft()
    _, errors = parse_overrides(s, {"shaft.stiffness": "-3 N*m/rad"})
    assert errors["shaft.stiffness"].endswith("got -3 N*m/rad")


def test_app_imports_no_private_name_of_another_package():
    bad = []
    for path in APP.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.level >= 2:  # from ..pkg import name
                bad += [f"{path.name}: {a.name}" for a in node.names if a.name.startswith("_")]
    assert not bad, bad
