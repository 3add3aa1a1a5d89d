"""Writing files: every file the package writes goes through :func:`atomic_write`.

A file is written under a hidden temporary name in its folder and moved into
place, so an interrupted run never leaves a half-written file; :func:`write_run`
writes a run's ``summary.json``, time-series CSV and any animation.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path


def atomic_write(path, write) -> Path:
    """Call ``write(tmp_path)`` and move the result to ``path``; returns ``path``.

    The temporary file keeps the real extension (writers pick the format by it).
    On any failure the temporary file is removed and the error re-raised.

    Parameters
    ----------
    path : str or Path
        The file to write.
    write : callable
        ``write(tmp_path)`` writes the content.

    Returns
    -------
    Path
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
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


def write_text(path, text: str) -> Path:
    """Write ``text`` atomically.

    Parameters
    ----------
    path : str or Path
        The file.
    text : str
        Its content.

    Returns
    -------
    Path
    """
    return atomic_write(path, lambda p: p.write_text(text))


def save_figure(fig, path, dpi: int = 120) -> Path:
    """Save a matplotlib figure atomically (the format from the extension).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or Path
        The file (``.png`` ...).
    dpi : int
        Resolution.

    Returns
    -------
    Path
    """
    return atomic_write(path, lambda p: fig.savefig(p, dpi=dpi))


def summary_json(res) -> str:
    """Deterministic JSON text of the run summary (same scene -> same bytes)."""
    return json.dumps(res.summary(), indent=2, allow_nan=False) + "\n"


def write_run(res, out) -> list[Path]:
    """Write everything a run produces into ``out``; returns the paths written.

    Parameters
    ----------
    res : Result
        A finished run.
    out : str or Path
        The output folder.

    Returns
    -------
    list of Path
    """
    out = Path(out)
    sc = res.scene
    csv_name = sc.output.csv if sc.output else "timeseries.csv"
    written = [
        atomic_write(out / csv_name, res.to_csv),
        write_text(out / "summary.json", summary_json(res)),
    ]
    if sc.output and sc.output.animation and not res.error:
        from .render import render_animation  # only scenes that ask for it pay for matplotlib

        written.append(
            atomic_write(
                out / sc.output.animation, lambda p: render_animation(res, p, fps=sc.output.fps)
            )
        )
    return written
