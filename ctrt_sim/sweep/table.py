"""The sweep CSV: resumable, one line per finished point, torn lines ignored."""

from __future__ import annotations

import csv
import io
import os
from pathlib import Path

from ..errors import CtrtError
from ..output.writers import atomic_write
from .spec import RESULT_COLUMNS, cell


class Table:
    """The sweep CSV: read what is done, append each finished point as one write(2) of one
    line, synced to disk. Values never contain a newline, so one line is one row and a
    line torn by a crash damages only itself (it is ignored and the point recomputed)."""

    def __init__(self, path: Path, columns: list[str]):
        self.path = path
        self.columns = columns
        self.n_keys = len(columns) - len(RESULT_COLUMNS)
        self.rows: dict[tuple, dict] = {}
        self.damaged = 0
        self.fd = None

    @staticmethod
    def line(fields) -> bytes:
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerow(fields)
        return buf.getvalue().encode("utf-8")

    def read(self) -> None:
        if not self.path.exists() or self.path.stat().st_size == 0:
            return
        lines = self.path.read_bytes().decode("utf-8", errors="replace").split("\n")
        header = _parse_line(lines[0])
        if header != self.columns:
            raise CtrtError(
                f"{self.path}: was written by a different sweep (columns "
                f"{', '.join(header or [])[:200]}); use another --out or remove the file"
            )
        for ln in lines[1:]:
            fields = _parse_line(ln)
            if fields is None or len(fields) != len(self.columns) or not fields[self.n_keys]:
                self.damaged += int(bool(ln.strip()))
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

    def append(self, key: tuple, result: dict) -> dict:
        row = dict(zip(self.columns[: self.n_keys], key, strict=True))
        row.update({c: cell(result.get(c)) for c in RESULT_COLUMNS})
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
        """Atomically rewrite in grid order, one row per key (rows of other grids kept last)."""
        inorder = set(order)
        keys = [k for k in order if k in self.rows] + [k for k in self.rows if k not in inorder]
        data = self.line(self.columns) + b"".join(
            self.line([self.rows[k][c] for c in self.columns]) for k in keys
        )
        atomic_write(self.path, lambda p: p.write_bytes(data))


def _parse_line(ln: str):
    ln = ln.rstrip("\r")
    if not ln:
        return None
    try:
        rows = list(csv.reader([ln], strict=True))
    except csv.Error:
        return None
    return rows[0] if len(rows) == 1 else None
