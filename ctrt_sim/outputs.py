"""Writing a run's results: ``summary.json``, the time-series CSV and any
animation, each written under a temporary name and moved into place, so an
interrupted run never leaves a half-written file."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path


def _atomic(path: Path, write) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    # hidden temporary name with the real extension (writers pick the format by it)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.part-", suffix=path.suffix, dir=path.parent)
    os.close(fd)
    try:
        write(Path(tmp))
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def summary_json(res) -> str:
    """Deterministic JSON text of the run summary (same scene -> same bytes)."""
    return json.dumps(res.summary(), indent=2, allow_nan=False) + "\n"


def write_run(res, out: Path, progress: bool = False) -> list[Path]:
    """Write everything a run produces into ``out``; returns the paths written."""
    out = Path(out)
    sc = res.scene
    csv_name = sc.output.csv if sc.output else "timeseries.csv"
    written = [
        _atomic(out / csv_name, res.to_csv),
        _atomic(out / "summary.json", lambda p: p.write_text(summary_json(res))),
    ]
    if sc.output and sc.output.animation and not res.error:
        from .render import render_animation  # only scenes that ask for it pay for matplotlib

        written.append(
            _atomic(
                out / sc.output.animation,
                lambda p: render_animation(res, p, fps=sc.output.fps, progress=progress),
            )
        )
    return written
