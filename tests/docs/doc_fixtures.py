"""Files that docs pages talk about without showing how they were made; a console block asks
for one with ``<!-- files: NAME -->`` and ``NAME(folder)`` writes them into its work folder."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def model_errors(folder: Path) -> None:
    """docs/model_files.md "Errors": one mistake each in examples/quarter_car.toml."""
    good = (ROOT / "examples" / "quarter_car.toml").read_text(encoding="utf-8")
    edits = {
        "neg.toml": [('"160 kN/m"', '"-2000 N/m"')],
        "dof.toml": [('between = ["wheel", "road"]', 'between = ["wheeel", "road"]')],
        "mass.toml": [('mass = "40 kg"', "")],
        "unit.toml": [('"16 kN/m"', '"16 kg"')],
        "dup.toml": [('name = "tyre"', 'name = "suspension"')],
        "ver.toml": [("schema_version = 1", "schema_version = 2")],
        "syn.toml": [('mass = "40 kg"', 'mass = "40 kg')],
        "free.toml": [('between = ["wheel", "road"]', 'between = ["wheel", "body"]'),
                      ('name = "tyre"', 'name = "second"')],
    }
    for name, changes in edits.items():
        text = good
        for old, new in changes:
            assert old in text, (name, old)
            text = text.replace(old, new)
        (folder / name).write_text(text, encoding="utf-8")
    (folder / "sing.toml").write_text('schema_version = 1\n[matrices]\ndofs = ["a", "b"]\n'
                                      "mass = [[1.0, 1.0], [1.0, 1.0]]\n"
                                      "stiffness = [[2.0, -1.0], [-1.0, 1.0]]\n", encoding="utf-8")


def short_105(folder: Path) -> None:
    """docs/monitoring.md "Bad input": 0.3 s of CWRU record 105 (drive end), too short to diagnose."""
    import numpy as np  # noqa: PLC0415

    import vibrolab  # noqa: PLC0415

    signal = vibrolab.read_signal(ROOT.parent / "shared" / "data" / "cwru" / "105.mat", channel="DE")
    x = signal.channel(0)[:3600]
    t = np.arange(x.size) / signal.fs
    np.savetxt(folder / "short_105.csv", np.column_stack([t, x]), delimiter=",", header="time_s,acc_g",
               comments="", fmt="%.9g")
