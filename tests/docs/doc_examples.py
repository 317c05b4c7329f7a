"""Run the examples of the Markdown docs: ```python (doctest ``>>>`` form) and ```console.

A ```console block holds ``$ vibrolab ...`` and ``$ python examples/...`` lines, each followed by
the output it printed (shell lines such as ``head`` or ``cut`` that show a file an earlier command
wrote run only inside a session, see ``session`` below); a
```python block is a doctest session. Outputs are compared token by token: text must match
(whitespace normalised) and numbers may differ by half a unit of the last printed digit or by a
relative 1e-3, whichever is larger, so a new numpy/scipy release that moves the last digit does
not fail while a changed result does. The page may show less than the command prints: table
rows or lines the command adds (in order), and JSON keys it adds, are allowed; a shown line or
key that changed or went missing fails.

A line ``...``, ``…`` or ``[... text ...]`` of a shown output stands for lines left out; ``$ vibrolab ... | head -N`` keeps
the first N lines. Every command runs in a fresh temporary folder holding a link to the repo's
``examples/`` and an empty ``docs/img/`` (and ``../shared`` as beside the repo), so files it
writes never land in the repo. A line ending in ``\\`` continues on the next.

HTML comments on the lines just above a fence steer it (several may be given):

- ``<!-- exit: 2 -->``: the commands of the block exit with status 2 (an error shown on
  purpose); ``<!-- exit: 2 2 0 -->`` gives one status per command.
- ``<!-- files: NAME -->``: the folder is first filled by ``doc_fixtures.NAME(folder)`` (the
  files the page talks about, e.g. broken model files).
- ``<!-- needs: shared-data -->``: skipped when ``../shared/data`` (the real recordings) is absent
  (implied where the example names ``../shared/data``).
- ``<!-- session: NAME -->``: the commands of every block of the page marked with NAME run in
  order in one folder, as one test (later commands read what earlier ones wrote); in a session a
  ``$ python ...`` line runs too.
- ``<!-- long -->``: runs only with ``VIBROLAB_LONG_TESTS=1`` (a block that takes > 5 s).

Regenerate the console outputs of a page after a deliberate change:

    python tests/docs/doc_examples.py --update docs/course.md
"""

from __future__ import annotations

import contextlib
import doctest
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
NUMBER = re.compile(r"[-+−]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")
FENCE = re.compile(r"^```(\w+)[^\n]*\n(.*?)^```", re.S | re.M)
MARKER = re.compile(r"^\s*<!--\s*([\w-]+)\s*:?\s*(.*?)\s*-->\s*$")
SHARED_DATA = ROOT.parent / "shared" / "data"
ELIDED = re.compile(r"^\s*(\.\.\.|…|\[\.\.\..*\])\s*$")  # a line standing for lines left out
HEAD = re.compile(r"\|\s*head\s+-n?\s*(\d+)\s*$")


@dataclass(frozen=True)
class Example:
    path: Path
    line: int
    kind: str  # "console" or "python"
    source: str  # the command, or the doctest text
    expected: str
    markers: dict = field(default_factory=dict, compare=False)
    index: int = 0  # the command's place in its console block

    @property
    def id(self) -> str:
        return f"{self.path.name}:{self.line}"


def _tokens(text: str) -> list[tuple[str, str]]:
    out, pos = [], 0
    for m in NUMBER.finditer(text):
        out += [("t", w) for w in text[pos:m.start()].split()]
        out.append(("n", m.group()))
        pos = m.end()
    out += [("t", w) for w in text[pos:].split()]
    # glue text fragments so that "5.0329Hz" and "5.0329 Hz" tokenise alike
    return out


def _close(got: str, want: str) -> bool:
    g, w = float(got.replace("−", "-")), float(want.replace("−", "-"))
    mantissa = re.split(r"[eE]", want)[0]
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    exponent = int(re.split(r"[eE]", want)[1]) if re.search(r"[eE]", want) else 0
    half_ulp = 0.5 * 10.0 ** (exponent - decimals)
    return abs(g - w) <= max(half_ulp * 1.000001, 1e-3 * abs(w))


def _json_subset(got, want) -> bool:
    if isinstance(want, dict):
        return isinstance(got, dict) and all(k in got and _json_subset(got[k], v) for k, v in want.items())
    if isinstance(want, list):
        return isinstance(got, list) and len(got) == len(want) and all(map(_json_subset, got, want))
    if isinstance(want, (int, float)) and not isinstance(want, bool):
        return isinstance(got, (int, float)) and not isinstance(got, bool) and _close(repr(got), repr(want))
    return got == want


def _ordered_lines(got: str, want: str) -> bool:
    """Every non-blank line of *want* matches a line of *got*, in order (rows may be added)."""
    lines = iter([line for line in got.splitlines() if line.strip()])
    return all(any(_same_tokens(g, w) for g in lines) for w in want.splitlines()
               if w.strip() and not ELIDED.match(w))


def outputs_match(got: str, want: str) -> bool:
    """True when *got* shows what *want* shows: the same text and numbers (within the tolerance
    above), where *got* may add table rows, lines or JSON keys that the page does not show."""
    if _same_tokens(got, want):
        return True
    if want.lstrip().startswith(("{", "[")):
        try:
            return _json_subset(json.loads(got), json.loads(want))
        except ValueError:
            pass  # a cut JSON text (`| head -N`): compared line by line
    return _ordered_lines(got, want)


def _same_tokens(got: str, want: str) -> bool:
    tg, tw = _tokens(got), _tokens(want)
    if len(tg) != len(tw):
        return False
    for (kg, vg), (kw, vw) in zip(tg, tw):
        if kg != kw or (kg == "t" and vg != vw) or (kg == "n" and not _close(vg, vw)):
            return False
    return True


def _markers(text: str, start: int) -> dict:
    """The ``<!-- key: value -->`` comments on the lines just above the fence at *start*."""
    found = {}
    for line in reversed(text[:start].splitlines()):
        m = MARKER.match(line)
        if m:
            found[m.group(1)] = m.group(2)
        elif line.strip():
            break
    return found


def collect(path: Path) -> list[Example]:
    text = path.read_text(encoding="utf-8")
    found = []
    for m in FENCE.finditer(text):
        kind, body = m.group(1), m.group(2)
        line = text.count("\n", 0, m.start()) + 1
        markers = _markers(text, m.start())
        if kind == "console":
            chunks = re.split(r"^\$ ", body, flags=re.M)
            offset, index = line + 1, 0
            for chunk in chunks[1:]:
                command, _, output = chunk.partition("\n")
                while command.endswith("\\") and output:   # a command continued on the next line
                    more, _, output = output.partition("\n")
                    command = command[:-1] + " " + more.strip()
                if command.startswith(("vibrolab", "python examples/")):
                    found.append(Example(path, offset, "console", command, output, markers, index))
                    index += 1
                offset += chunk.count("\n")
        elif kind == "python" and ">>>" in body:
            found.append(Example(path, line, "python", body, "", markers))
    return found


def expected_status(example: Example) -> int:
    """The exit status the page shows for a command: 0 unless an ``exit`` marker says."""
    codes = example.markers.get("exit", "0").split()
    return int(codes[example.index] if len(codes) > 1 else codes[0])


def skip_reason(example: Example) -> str | None:
    """Why *example* cannot run here (None when it can)."""
    needs = example.markers.get("needs") == "shared-data" or "../shared/data" in example.source
    if needs and not SHARED_DATA.is_dir():
        return f"needs the real recordings in {SHARED_DATA}"
    if "long" in example.markers and os.environ.get("VIBROLAB_LONG_TESTS") != "1":
        return "a long example (> 5 s): runs with VIBROLAB_LONG_TESTS=1"
    return None


def _work_folder(folder: Path, example: Example) -> None:
    (folder / "examples").symlink_to(ROOT / "examples")
    (folder / "docs" / "img").mkdir(parents=True)
    if "files" in example.markers:
        import doc_fixtures  # noqa: PLC0415 - beside this file

        getattr(doc_fixtures, example.markers["files"].replace("-", "_"))(folder)


def run_console(command: str, example: Example | None = None, work: Path | None = None) -> tuple[int, str]:
    """Run a ``vibrolab ...`` line of a page in a fresh temporary folder (or in *work*, a folder
    from :func:`work_folder`); (status, output).

    It runs in this process (``vibrolab.cli.main.main``, stdout and stderr captured together):
    a fresh interpreter per command would cost seconds of imports each. ``VIBROLAB_DOCS_SUBPROCESS=1``
    runs each in its own interpreter instead (a debugging aid: its stderr follows stdout, so a block
    that shows a warning before the output reads differently). A ``python ...`` line (in a
    session) always runs in its own."""
    if work is None:
        with work_folder(example or Example(ROOT, 0, "console", command, "")) as fresh:
            return run_console(command, example, fresh)
    head = HEAD.search(command)
    quiet = re.search(r">\s*/dev/null\s*(#.*)?$", command)  # stdout dropped: stderr shown
    line = command[:head.start()] if head else command[:quiet.start()] if quiet else command
    argv = shlex.split(line, comments=True)
    argv = [match for a in argv for match in (_glob(work, a) or [a])]   # as a shell expands *
    if argv[0] == "python":
        proc = subprocess.run([sys.executable, *argv[1:]], cwd=work, capture_output=True, text=True, timeout=300,
                              env=dict(os.environ, PYTHONPATH=str(ROOT / "src"), MPLBACKEND="Agg"))
        rc, out, err = proc.returncode, proc.stdout + proc.stderr, proc.stderr
    elif os.environ.get("VIBROLAB_DOCS_SUBPROCESS") == "1":
        rc, out, err = _run_subprocess(argv[1:], str(work))
    else:
        rc, out, err = _run_in_process(argv[1:], str(work))
    output = err if quiet else out
    if head:
        output = "".join(output.splitlines(keepends=True)[:int(head.group(1))])
    return rc, output


@contextlib.contextmanager
def work_folder(example: Example):
    """A temporary folder to run *example* in (see the module docstring); removed afterwards."""
    with tempfile.TemporaryDirectory(prefix="vibrolab-docs-") as tmp:
        work = Path(tmp) / "repo"   # beside it a link to ../shared, as the repo root has
        work.mkdir()
        if SHARED_DATA.parent.is_dir():
            (Path(tmp) / "shared").symlink_to(SHARED_DATA.parent)
        _work_folder(work, example)
        yield work


def _glob(folder: Path, pattern: str) -> list[str]:
    import glob  # noqa: PLC0415

    if not any(c in pattern for c in "*?["):
        return []
    return sorted(os.path.relpath(p, folder) for p in glob.glob(str(folder / pattern)))


def _run_subprocess(argv: list[str], cwd: str) -> tuple[int, str, str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"), OPENBLAS_NUM_THREADS="1", MPLBACKEND="Agg",
               COLUMNS="100")
    code = "import sys; from vibrolab.cli.main import main; sys.exit(main(sys.argv[1:]))"
    proc = subprocess.run([sys.executable, "-c", code, *argv], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=300)
    return proc.returncode, proc.stdout + proc.stderr, proc.stderr


def _run_in_process(argv: list[str], cwd: str) -> tuple[int, str, str]:
    """(status, stdout and stderr as a terminal shows them, stderr alone)."""
    import contextlib  # noqa: PLC0415
    import io  # noqa: PLC0415
    import warnings  # noqa: PLC0415

    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    from vibrolab.cli.main import main  # noqa: PLC0415

    raw, raw_err = io.BytesIO(), io.BytesIO()  # UTF-8 streams, as a terminal: sympy prints Unicode only then

    class Both(io.RawIOBase):  # stderr goes to the terminal (in order, with stdout) and is kept apart
        def writable(self):
            return True

        def write(self, b):
            raw.write(b)
            return raw_err.write(b)

    buffer = io.TextIOWrapper(raw, encoding="utf-8", write_through=True)
    errors = io.TextIOWrapper(Both(), encoding="utf-8", write_through=True)
    here, columns = os.getcwd(), os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "100"
    os.chdir(cwd)
    try:
        with contextlib.redirect_stdout(buffer), contextlib.redirect_stderr(errors), \
                warnings.catch_warnings():
            warnings.resetwarnings()  # as a fresh interpreter: no "already shown" warnings
            try:
                rc = main(argv)
            except SystemExit as stop:
                rc = stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
    finally:
        os.chdir(here)
        if columns is None:
            os.environ.pop("COLUMNS", None)
        else:
            os.environ["COLUMNS"] = columns
        import matplotlib.pyplot as plt  # noqa: PLC0415

        plt.close("all")
    buffer.flush(), errors.flush()
    return int(rc or 0), raw.getvalue().decode("utf-8"), raw_err.getvalue().decode("utf-8")


class _Checker(doctest.OutputChecker):
    def check_output(self, want, got, optionflags):
        return outputs_match(got, want) or super().check_output(want, got, optionflags)


def run_python(example: Example) -> list[str]:
    """Run a doctest block; return the failure reports (empty when it passes)."""
    parser = doctest.DocTestParser()
    test = parser.get_doctest(example.source, {"__name__": "__docs__"}, example.id, str(example.path), example.line)
    failures: list[str] = []

    class Runner(doctest.DocTestRunner):
        def report_failure(self, out, test, ex, got):
            failures.append(f"line {example.line + ex.lineno + 1}: {ex.source.strip()}\nexpected:\n{ex.want}got:\n{got}")

        def report_unexpected_exception(self, out, test, ex, exc_info):
            failures.append(f"line {example.line + ex.lineno + 1}: {ex.source.strip()}\nraised {exc_info[1]!r}")

    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        Runner(checker=_Checker(), optionflags=doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS).run(
            test, out=lambda s: None)
    finally:
        os.chdir(cwd)
    return failures


def update(path: Path) -> int:
    """Rewrite the console outputs of *path* with what the commands print now."""
    text = path.read_text(encoding="utf-8")

    def fix_block(m):
        if m.group(1) != "console":
            return m.group(0)
        markers = _markers(text, m.start())
        parts = re.split(r"^\$ ", m.group(2), flags=re.M)
        new, index = [parts[0]], 0
        for chunk in parts[1:]:
            command, _, output = chunk.partition("\n")
            if command.startswith("vibrolab"):
                output = run_console(command, Example(path, 0, "console", command, "", markers, index))[1]
                index += 1
                output = output if output.endswith("\n") else output + "\n"
            new.append(command + "\n" + output)
        header = m.group(0).split("\n", 1)[0]
        return header + "\n" + "$ ".join(new) + "```"

    path.write_text(FENCE.sub(fix_block, text), encoding="utf-8")
    return 0


if __name__ == "__main__":
    if len(sys.argv) >= 3 and sys.argv[1] == "--update":
        sys.exit(max(update(Path(p)) for p in sys.argv[2:]))
    print(__doc__)
