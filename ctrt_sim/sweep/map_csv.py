"""map.csv: one row per (material, mu_s, r_c) of a computed map
(:class:`ctrt_sim.sweep.map.MapResult`), every number written whole (its ``repr``)."""

from __future__ import annotations

import math

import numpy as np

MAP_COLUMNS = [
    "material",
    "r_c",
    "mu_s",
    "outcome",
    "mu_rest",
    "T_release_T0",
    "r_h",
    "R_h",
    "R_rim",
    "T_release_N_per_m",
    "edge_force_N",
]
CSV_KEYS = [{"T_release_T0": "T_release"}.get(c, c) for c in MAP_COLUMNS[1:]]  # data keys


def _texts(a) -> np.ndarray:
    """The cells of one column as text, whole: strings as they are, numbers as their
    ``repr`` (which reads back to the same float), an empty cell where undefined.
    Each distinct value is formatted once."""
    a = np.asarray(a).ravel()
    if a.dtype == object:
        return a.astype(str).astype(object)
    # by bit pattern, so that -0.0 keeps its sign
    bits, inv = np.unique(a.astype(float).view(np.int64), return_inverse=True)
    txt = np.array(
        [repr(v) if math.isfinite(v) else "" for v in bits.view(float).tolist()] or [""],
        dtype=object,
    )
    return txt[inv.ravel()]


def _field(text: str) -> str:
    """One field as the ``csv`` module writes it (quoted if it has to be)."""
    import csv
    import io

    buf = io.StringIO()
    csv.writer(buf).writerow([text, ""])
    return buf.getvalue()[: -len(",\r\n")]


def map_csv_text(res) -> str:
    """The text of ``map.csv`` (what :func:`write_map_csv` writes), built column by column.

    Parameters
    ----------
    res : MapResult
        The computed map.

    Returns
    -------
    str
        One header line and one row per (material, mu_s, r_c), rows in that order
        (``mu_s`` the slower), lines ended by ``CRLF`` as the ``csv`` module ends them.
    """
    return "".join(_csv_parts(res))


def _csv_parts(res):
    """The header line, then each material's rows (formatted here unless a pool did)."""
    yield ",".join(MAP_COLUMNS) + "\r\n"
    for label in res.labels:
        rows = res.csv_rows.get(label)
        yield rows if rows is not None else _csv_rows(label, res.data[label])


def _csv_lines(label, d) -> list[str]:
    """The lines of one material's rows (without their ends), from its arrays ``d``, in
    the order of their cells (``mu_s`` the slower)."""
    n = d["r_c"].size
    cols = [np.full(n, _field(label), dtype=object)]
    cols += [_texts(d[k]) if k in d else np.full(n, "", dtype=object) for k in CSV_KEYS]
    return [",".join(r) for r in zip(*(c.tolist() for c in cols), strict=True)]


def _csv_rows(label, d) -> str:
    """The rows of one material (each line ended by ``CRLF``), from its arrays ``d``."""
    rows = _csv_lines(label, d)
    return "\r\n".join(rows) + "\r\n" if rows else ""


def _csv_row_texts(label, d) -> list[str]:
    """The rows of one material as one text per ``mu_s`` row (each line ended by
    ``CRLF``), from its 2-D arrays ``d``."""
    lines, width = _csv_lines(label, d), max(d["r_c"].shape[1], 1)
    return ["\r\n".join(lines[j : j + width]) + "\r\n" for j in range(0, len(lines), width)]


def write_map_csv(res, path) -> None:
    """One row per (material, r_c, mu_s); empty cells where a quantity is undefined.
    The text of :func:`map_csv_text`, written a material at a time.

    Parameters
    ----------
    res : MapResult
        The computed map.
    path : str or Path
        The CSV file.
    """
    with open(path, "w", newline="") as fh:
        fh.writelines(_csv_parts(res))
