"""Held-out real recordings (issue 16): right / inconclusive / missed / wrong per split and class.

Run:  OPENBLAS_NUM_THREADS=1 python benchmarks/bench_heldout.py /work/heldout [/work/heldout_extra ...] [--json out.json]
      [--both-channels]  (CWRU records with DE:6205 and FE:6203 both given, ``diagnose_channels``)
      (or the folders in ``VIBROLAB_HELDOUT``, separated by ``:``)

The data are not in the repository (a benchmark, not a CI test).  Each folder holds

* CWRU ``.mat`` files named ``<group>__<label>.mat``: group ``12k_DE`` (drive-end faults, DE
  channel, bearing 6205), ``12k_FE`` (fan-end faults, FE channel, bearing 6203), ``48k_DE``
  (48 kHz, DE, 6205), ``Normal`` (healthy: both channels, DE with the 6205 and FE with the 6203);
  labels ``B``/``IR``/``OR`` + size (``007`` … ``028``, mils) [+ ``@3/@6/@12``] + ``_<load hp>``;
  the speed is the file's RPM variable, or the nominal 1797/1772/1750/1730 rpm by load;
* ``.npz`` files with keys ``x``, ``fs``, ``speed_hz``, ``bearing``, ``truth``
  (``inner``/``outer``/``ball``/``healthy``) and ``units``; with ``n_elements``,
  ``element_diameter_m``, ``pitch_diameter_m`` and ``contact_angle_deg`` the bearing is built
  from that geometry (``bearing`` is then only its name).

Every record is diagnosed as a new user would (the equivalent of a one-column CSV with ``--fs``,
``--bearing``, ``--speed``): ``diagnose(x, fs=, bearing=, speed_hz=, units=)``.

Outcome per record: **right** (the first named bearing family is the true one and no other
bearing family is named; for a healthy record: nothing named), **wrong** (another family named —
the worst outcome), **inconclusive** (nothing named, the verdict inconclusive or candidates
given), **missed** (no_fault).

Splits (the honest protocol of issue 16): ``dev`` — CWRU loads 0 and 2 (``*_0``, ``*_2``), the
records thresholds may be tuned on; ``check`` — loads 1 and 3 and every record of a folder
named ``*extra*`` (or any record without a load suffix), only measured.
"""

from __future__ import annotations

import argparse
import collections
import glob
import json
import os
import re
import sys
import time
import warnings

import numpy as np

SHORT = {"bearing_outer_race": "outer", "bearing_inner_race": "inner", "bearing_rolling_element": "ball", "bearing_cage": "cage"}
CLASSES = ("inner", "outer", "ball", "healthy")
OUTCOMES = ("right", "inconclusive", "missed", "wrong")
NOMINAL_RPM = (1797.0, 1772.0, 1750.0, 1730.0)  # CWRU rig, by motor load 0–3 hp


def cwru_truth(label: str) -> str:
    if label.lower().startswith("normal"):
        return "healthy"
    m = re.match(r"(B|IR|OR)", label)
    if m is None:
        raise ValueError(f"cannot tell the fault of {label!r}")
    return {"B": "ball", "IR": "inner", "OR": "outer"}[m.group(1)]


def _load(label: str):
    m = re.search(r"_(\d)$", label)
    return int(m.group(1)) if m else None


def split_of(folder: str, label: str) -> str:
    load = _load(label)
    if "extra" in os.path.basename(os.path.normpath(folder)) or load is None:
        return "check"
    return "dev" if load in (0, 2) else "check"


def _mat_record(path: str):
    """(group, label, variables, fs, shaft speed Hz) of a CWRU ``<group>__<label>.mat``."""
    import scipy.io

    grp, label = os.path.basename(path)[:-4].split("__", 1)
    d = scipy.io.loadmat(path)
    rpm = [float(np.ravel(v)[0]) for k, v in d.items() if k.endswith("RPM")]
    fs = 48000.0 if grp.startswith("48k") or label.lower().startswith("normal") else 12000.0
    return grp, label, d, fs, (rpm[0] if rpm else NOMINAL_RPM[_load(label) or 0]) / 60.0


def _mat_cases(folder: str, path: str):
    grp, label, d, fs, speed = _mat_record(path)
    if grp.lower().startswith("normal") or label.lower().startswith("normal"):
        chans = [("DE", "6205"), ("FE", "6203")]
    elif "FE" in grp:
        chans = [("FE", "6203")]
    else:
        chans = [("DE", "6205")]
    for ch, brg in chans:
        key = [k for k in d if k.endswith(f"_{ch}_time")]
        if key:
            yield (f"{grp}/{label}[{ch}]", cwru_truth(label), np.ravel(d[key[0]]).astype(float), fs, brg, speed, "g",
                   split_of(folder, label))


def _npz_case(folder: str, path: str):
    with np.load(path, allow_pickle=False) as z:
        x = np.ravel(z["x"]).astype(float)
        fs, sp = float(z["fs"]), float(z["speed_hz"])
        brg, tru = str(z["bearing"]), str(z["truth"])
        units = str(z["units"]) if "units" in z.files else "g"
        if " " in units.strip():  # a note such as "g (assumed; …)": its unit word
            m = re.search(r"(?<![\w/])(g|m/s\^?2)(?![\w/])", units)
            units = m.group(1) if m else "g"
        if "n_elements" in z.files:  # geometry given: the bearing text is a description, not a designation
            import math

            from vibrolab.monitoring.machine import Bearing

            brg = Bearing(brg, int(z["n_elements"]), float(z["element_diameter_m"]), float(z["pitch_diameter_m"]),
                          math.radians(float(z["contact_angle_deg"])))
    name = os.path.basename(path)[:-4]
    tru = {"normal": "healthy", "ir": "inner", "or": "outer", "b": "ball"}.get(tru.lower(), tru.lower())
    return name, tru, x, fs, brg, sp, units, split_of(folder, name)


def cases(folders):
    for folder in folders:
        for path in sorted(glob.glob(os.path.join(folder, "*.mat")) + glob.glob(os.path.join(folder, "*.npz"))):
            if path.endswith(".mat") and "__" in os.path.basename(path):
                yield from _mat_cases(folder, path)
            elif path.endswith(".npz"):
                yield _npz_case(folder, path)


def outcome(truth: str, named: list, candidates: list, verdict: str) -> tuple[str, str]:
    """(what was said, outcome) of one record."""
    said = named[0] if named else ("inconclusive" if verdict == "inconclusive" or candidates else "no_fault")
    if truth == "healthy":
        return said, "right" if not named else "wrong"
    if named:
        return said, "right" if named[0] == truth and len(set(named)) == 1 else "wrong"
    return said, "inconclusive" if said == "inconclusive" else "missed"


def run_one(label, truth, x, fs, brg, sp, units, split, **kw):
    from vibrolab.exceptions import VibrolabWarning
    from vibrolab.monitoring.diagnose import diagnose

    t0 = time.process_time()
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always", VibrolabWarning)
        d = diagnose(x, fs=fs, bearing=brg, speed_hz=sp, units=units, **kw)
    cpu = time.process_time() - t0
    named = [SHORT[r.fault] for r in d.findings if r.fault in SHORT]
    cand = [SHORT[r.fault] for r in d.candidates if r.fault in SHORT]
    said, res = outcome(truth, named, cand, d.verdict)
    conf = next((r.confidence for r in d.findings if r.fault in SHORT), None)
    return dict(record=label, split=split, truth=truth, said=said, named=named, candidates=cand, outcome=res,
                verdict=d.verdict, confidence=conf, warnings=len(w), cpu_s=cpu, ntn_bearing=ntn_bearing(label))


def ntn_bearing(label: str) -> bool:
    """A CWRU 0.028″/0.040″ fault: seeded in an NTN bearing whose geometry CWRU does not list.

    CWRU Bearing Data Center, "Apparatus & Procedures" and "Fault Specifications" pages: SKF
    bearings for the 0.007–0.021″ faults, NTN equivalents for the 0.028″ and 0.040″ faults.
    """
    return re.search(r"(?:^|/)(B|IR|OR)0(28|40)", label) is not None


def rates(sel) -> str:
    """Per-class share named right, beside the issue's bar."""
    out = []
    for c, bar in (("inner", 95), ("outer", 90)):
        cs = [r for r in sel if r["truth"] == c]
        if cs:
            right = sum(r["outcome"] == "right" for r in cs)
            out.append(f"{c} {100 * right / len(cs):.0f} % (bar {bar} %)")
    faulty = [r for r in sel if r["truth"] != "healthy"]
    if faulty:
        out.append(f"all faulty {100 * sum(r['outcome'] == 'right' for r in faulty) / len(faulty):.0f} % (bar 80 %)")
    return "  rates: " + ", ".join(out)


def summary(rows) -> str:
    lines = []
    views = [(s, f"{s} split", [r for r in rows if s == "all" or r["split"] == s]) for s in ("dev", "check", "all")]
    views.append(("skf", "all split, SKF bearings only (0.028/0.040 in NTN records set aside)",
                  [r for r in rows if not r.get("ntn_bearing")]))
    for split, title, sel in views:
        if not sel or (split == "skf" and len(sel) == len(rows)):
            continue
        lines.append(f"\n{title} ({len(sel)} records)")
        lines.append(f"  {'class':8s} " + " ".join(f"{o:>12s}" for o in OUTCOMES) + "      n")
        for c in CLASSES:
            cs = [r for r in sel if r["truth"] == c]
            if cs:
                cnt = collections.Counter(r["outcome"] for r in cs)
                lines.append(f"  {c:8s} " + " ".join(f"{cnt[o]:12d}" for o in OUTCOMES) + f" {len(cs):6d}")
        faulty = [r for r in sel if r["truth"] != "healthy"]
        if faulty:
            right = sum(r["outcome"] == "right" for r in faulty)
            wrong = sum(r["outcome"] == "wrong" for r in faulty)
            lines.append(f"  faulty: {right}/{len(faulty)} right ({100 * right / len(faulty):.0f} %), {wrong} wrong names; "
                         f"healthy false alarms: {sum(r['outcome'] == 'wrong' for r in sel if r['truth'] == 'healthy')}")
            lines.append(rates(sel))
    return "\n".join(lines)


def both_channel_rows(folders):
    """CWRU records diagnosed with both channels (``diagnose_channels``, DE:6205 and FE:6203).

    Right: the true family named, and named only on the faulty end's bearing; a family named on
    the other end's bearing is **wrong** (the rig's other bearing is healthy), as is any other family.
    """
    from vibrolab.monitoring.multichannel import diagnose_channels
    from vibrolab.signal.record import Signal

    rows = []
    for folder in folders:
        for path in sorted(glob.glob(os.path.join(folder, "*__*.mat"))):
            if "__normal" in os.path.basename(path).lower():
                continue
            grp, label, d, fs, speed = _mat_record(path)
            de, fe = ([k for k in d if k.endswith(f"_{c}_time")] for c in ("DE", "FE"))
            if not de or not fe:
                continue
            sig = Signal(np.vstack([np.ravel(d[de[0]]), np.ravel(d[fe[0]])]).astype(float), fs, ("DE", "FE"), ("g", "g"), path)
            t0 = time.process_time()
            m = diagnose_channels(sig, [("DE", "6205"), ("FE", "6203")], speed_hz=speed, units="g")
            end = "FE" if "FE" in grp else "DE"
            named = [(r.evidence["channel"], SHORT[r.fault]) for r in m.findings if r.fault in SHORT]
            truth = cwru_truth(label)
            if named:
                res = "right" if {f for _, f in named} == {truth} and all(c == end for c, _ in named) else "wrong"
            else:
                res = "inconclusive" if m.verdict == "inconclusive" or m.candidates else "missed"
            rows.append(dict(record=f"{grp}/{label}[DE+FE]", split=split_of(folder, label), truth=truth,
                             said=",".join(f"{c}:{f}" for c, f in named) or m.verdict, named=[f for _, f in named],
                             candidates=[], outcome=res, verdict=m.verdict, confidence=None, warnings=0,
                             cpu_s=time.process_time() - t0, ntn_bearing=ntn_bearing(label)))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folders", nargs="*")
    ap.add_argument("--json", help="write the per-record rows here")
    ap.add_argument("--split", choices=("dev", "check", "all"), default="all", help="diagnose only this split")
    ap.add_argument("--method", default="auto")
    ap.add_argument("--both-channels", action="store_true",
                    help="CWRU records with both channels given (DE:6205, FE:6203) instead of the faulty end's alone")
    a = ap.parse_args(argv)
    folders = a.folders or [p for p in os.environ.get("VIBROLAB_HELDOUT", "").split(":") if p]
    if not folders:
        ap.error("give the folder(s) of held-out records, or set VIBROLAB_HELDOUT")
    warnings.simplefilter("ignore")
    rows = []
    for case in ([] if a.both_channels else cases(folders)):
        if a.split != "all" and case[-1] != a.split:
            continue
        r = run_one(*case, method=a.method)
        rows.append(r)
        conf = "" if r["confidence"] is None else f"{r['confidence']:.2f}"
        print(f"{r['split']:5s} {r['record']:34s} {r['truth']:8s} {r['said']:13s} {r['outcome']:12s} {r['verdict']:12s} "
              f"{conf:5s} cand={','.join(r['candidates'])}", flush=True)
    if a.both_channels:
        for r in both_channel_rows(folders):
            if a.split == "all" or r["split"] == a.split:
                rows.append(r)
                print(f"{r['split']:5s} {r['record']:34s} {r['truth']:8s} {r['said']:22s} {r['outcome']:12s}", flush=True)
    print(summary(rows))
    cpu = [r["cpu_s"] for r in rows]
    if cpu:
        print(f"\nCPU per record: median {1e3 * float(np.median(cpu)):.0f} ms (process time; shared machine)")
    if a.json:
        from vibrolab.io.atomic import write_text_atomic
        from vibrolab.io.output import OutputError, guarded

        try:
            with guarded():  # never over a file vibrolab did not write (a record, another tool's JSON)
                write_text_atomic(a.json, json.dumps(rows, indent=1))
        except OutputError as exc:
            raise SystemExit(f"error: --json: {exc}") from None
    return rows


if __name__ == "__main__":
    main(sys.argv[1:])
