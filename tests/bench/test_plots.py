"""The bench plots place their tolerance labels where they overprint neither each other
nor the data (curves and markers), even where two methods' curves cross."""

import itertools

from ctrt_sim.bench.plots import work_precision_figure

INFO = {"cpus": 2, "python": "3.11", "repeats": 1}


def _rows():
    """Two methods whose points nearly coincide (the overprint seen in the quick bench)
    and a third far away, over two states; a Hookean floor line."""
    rows = []
    for state in ("a", "b"):
        for k, tol in enumerate((1e-4, 1e-6, 1e-8, 1e-10)):
            for m, (e, t) in {
                "shooting": (tol * 1e-2, 3e-4 * (1 + 0.2 * k)),
                "guess off": (tol * 1.2e-2, 3.1e-4 * (1 + 0.2 * k)),
                "batch": (tol * 1e-3, 2e-5 * (1 + 0.5 * k)),
            }.items():
                rows.append(dict(state=state, method=m, tol=tol, error=e, time_s=t))
        rows.append(dict(state=state, method="Hookean floor", tol=0, error=0.0, time_s=6e-5))
    return rows


def test_labels_overlap_neither_each_other_nor_the_data():
    fig = work_precision_figure(_rows(), "test", INFO)
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    n_labels = 0
    for ax in fig.axes:
        boxes = [t.get_window_extent(r) for t in ax.texts if t.get_text()]
        n_labels += len(boxes)
        for a, b in itertools.combinations(boxes, 2):
            assert not a.overlaps(b), (a, b)
        for ln in ax.lines:
            path = ln.get_transform().transform_path(ln.get_path())
            pts = ln.get_transform().transform(ln.get_xydata())
            for bb in boxes:
                assert not path.intersects_bbox(bb, filled=False), (ln.get_label(), bb)
                assert not any(bb.contains(x, y) for x, y in pts)
    assert n_labels >= 2 * 12 * 0.6  # most tolerance labels are kept (24 asked, 2 floors)
