"""The sweep CSV: resumable, one whole line per finished point, torn lines ignored."""

from __future__ import annotations

import csv
import io
import os
from pathlib import Path

from ..errors import CtrtError
from ..output.writers import atomic_write
from .spec import DIGEST_COLUMN, RESULT_COLUMNS, cell


class Table:
    """The sweep CSV: read what is done, append each finished point as one write(2) of one
    line, synced to disk. Values never contain a newline, so one line is one row and a
    line torn by a crash damages only itself (it is ignored and the point recomputed).

    The columns are the grid keys, :data:`RESULT_COLUMNS` and the input digest. A file
    with the same columns but no digest (written by an earlier ctrt-sim) is read as
    ``undigested``: its rows are counted, never reused.
    """

    def __init__(self, path: Path, keys):
        self.path = path
        self.n_keys = len(keys)
        self.columns = list(keys) + RESULT_COLUMNS + [DIGEST_COLUMN]
        self.rows: dict[tuple, dict] = {}
        self.damaged = 0
        self.undigested = 0  # rows of an earlier version's file (no digest column)
        self.fd = None

    @staticmethod
    def line(fields) -> bytes:
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerow(fields)
        return buf.getvalue().encode("utf-8")

    def read(self) -> None:
        """Read the rows on disk (none if there is no file).

        Raises
        ------
        CtrtError
            The file has the columns of another sweep.
        """
        self.rows, self.damaged, self.undigested = {}, 0, 0
        if not self.path.exists() or self.path.stat().st_size == 0:
            return
        lines = self.path.read_bytes().decode("utf-8", errors="replace").split("\n")
        header = _parse_line(lines[0])
        columns = self.columns
        if header == self.columns[:-1]:  # no digest: an earlier version wrote it
            columns = header
        elif header != self.columns:
            raise CtrtError(
                f"{self.path}: was written by a different sweep (columns "
                f"{', '.join(header or [])[:200]}); use another --out or remove the file"
            )
        for ln in lines[1:]:
            fields = _parse_line(ln)
            if fields is None or len(fields) != len(columns) or not fields[self.n_keys]:
                self.damaged += int(bool(ln.strip()))
                continue
            if columns is not self.columns:
                self.undigested += 1
                continue
            row = dict(zip(self.columns, fields, strict=True))
            self.rows[tuple(fields[: self.n_keys])] = row  # the last row of a key wins

    def open(self) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        new = not self.path.exists() or self.path.stat().st_size == 0
        torn = False
        if not new:
            with open(self.path, "rb") as fh:
                fh.seek(-1, os.SEEK_END)
                torn = fh.read(1) != b"\n"
        self.fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        if new:
            self._write(self.line(self.columns))
        elif torn:  # end the torn line; it is ignored as damaged
            self._write(b"\n")

    def append(self, key: tuple, result: dict, digest: str) -> dict:
        """Append one finished point as one whole line (its input digest last)."""
        row = dict(zip(self.columns[: self.n_keys], key, strict=True))
        row.update({c: cell(result.get(c)) for c in RESULT_COLUMNS})
        row[DIGEST_COLUMN] = digest
        self._write(self.line([row[c] for c in self.columns]))
        self.rows[key] = row
        return row

    def _write(self, data: bytes) -> None:
        n = os.write(self.fd, data)
        while n < len(data):  # only on a full disk or the like
            n += os.write(self.fd, data[n:])
        os.fsync(self.fd)

    def close(self):
        if self.fd is not None:
            os.close(self.fd)
            self.fd = None

    def rewrite(self, order: list[tuple]) -> None:
        """Atomically rewrite the rows of ``order`` in that order, one row per key; rows of
        other keys are left out (the caller has set them aside)."""
        data = self.line(self.columns) + b"".join(
            self.line([self.rows[k][c] for c in self.columns]) for k in order if k in self.rows
        )
        atomic_write(self.path, lambda p: p.write_bytes(data))

    def write_rows(self, path: Path, keys) -> Path:
        """Atomically write the rows of ``keys`` (this table's columns) to ``path``."""
        data = self.line(self.columns) + b"".join(
            self.line([self.rows[k][c] for c in self.columns]) for k in keys
        )
        return atomic_write(path, lambda p: p.write_bytes(data))


def _parse_line(ln: str):
    ln = ln.rstrip("\r")
    if not ln:
        return None
    try:
        rows = list(csv.reader([ln], strict=True))
    except csv.Error:
        return None
    return rows[0] if len(rows) == 1 else None
