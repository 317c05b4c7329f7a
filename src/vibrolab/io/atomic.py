"""Atomic file output: a failure midway never leaves a half-written file behind.

Every output also passes the overwrite policy of :mod:`vibrolab.io.output` here (never over an
input, the suffix must match the format, an existing file only if vibrolab wrote it).
"""

from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def atomic_path(path, suffix: str | None = None, *, record: bool = True):
    """Yield a temporary path beside ``path``; on success it is renamed onto ``path``.

    Writers that need a file name (matplotlib ``savefig``, ``numpy.savez``, parquet) write to
    the yielded path; if the block raises, the temporary file is removed and ``path`` keeps
    whatever it held before.  ``record=False`` keeps a scratch file (batch parts) out of the
    record of written files.
    """
    from . import output

    output.check_target(path)
    path = Path(path)
    if path.parent and not path.parent.exists():
        raise FileNotFoundError(2, f"its folder {str(path.parent)!r} does not exist", str(path))
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=suffix or path.suffix, dir=path.parent or ".")
    os.close(fd)
    try:
        yield Path(tmp)
        output.check_content(tmp, path)
        output.mark(tmp)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the file normal permissions
        os.replace(tmp, path)
        if record:
            output.record(path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text_atomic(path, text: str, encoding: str = "utf-8", *, record: bool = True) -> None:
    with atomic_path(path, record=record) as tmp:
        tmp.write_text(text, encoding=encoding)


def write_bytes_atomic(path, data: bytes) -> None:
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
