"""The paper's figure set (Meng et al., Figs. 6-9 and 12-17) and extras, as PNG.

Each figure has a pure data function (:mod:`.data`: plain floats and numpy
arrays, no matplotlib) and a drawing function (:mod:`.paper`, :mod:`.extras`)
returning a matplotlib ``Figure``, so tests can check what is plotted against
the model; :data:`FIGURES` pairs them by file name and :func:`make_figures`
writes the set (``ctrt-sim figures``). Conventions follow the paper: lengths in
coin radii R_c, tensions in T0 = 4 G h0, sheet rim at r_m = 1.2.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import CtrtError, WorkerDiedError
from ..output._mpl import freeze_layout
from ..output.writers import atomic_write
from ._draw import figure, plot_validity
from .curves import (
    crossings,
    fold_end,
    mu_vs_rh,
    profile_state,
    release_locus,
    rh_vs_rc,
    shared_curves,
)
from .data import (
    fig06_data,
    fig12_data,
    fig13_data,
    fig14_data,
    fig15_data,
    fig16_data,
    fig17_data,
    materials,
    materials_mu_data,
    materials_profile_data,
    materials_release_data,
    materials_rh_data,
    profiles_data,
    timeline_data,
)
from .extras import (
    build_materials_mu,
    build_materials_profiles,
    build_materials_release,
    build_materials_rh,
    build_timeline,
)
from .paper import (
    build_fig06,
    build_fig07,
    build_fig08,
    build_fig09,
    build_fig12,
    build_fig13,
    build_fig14,
    build_fig15,
    build_fig16,
    build_fig17,
)
from .runaway import build_runaway, runaway_data

__all__ = [
    "FIGURES",
    "crossings",
    "figure_groups",
    "figure",
    "fold_end",
    "make_figures",
    "materials",
    "mu_vs_rh",
    "plot_validity",
    "profile_state",
    "release_locus",
    "rh_vs_rc",
]

DPI = 120  # the PNGs' resolution

FIGURES = {
    "fig06_Rh_vs_rc": (fig06_data, build_fig06),
    "fig07_R_profiles": (profiles_data, build_fig07),
    "fig08_tensions": (profiles_data, build_fig08),
    "fig09_thickness": (profiles_data, build_fig09),
    "fig12_mu_vs_rh_hookean": (fig12_data, build_fig12),
    "fig13_R_models_rc05": (fig13_data, build_fig13),
    "fig14_R_models_rc02": (fig14_data, build_fig14),
    "fig15_Rh_vs_rc_models": (fig15_data, build_fig15),
    "fig16_mu_vs_rh_models": (fig16_data, build_fig16),
    "fig17_Rh_vs_rc_stability": (fig17_data, build_fig17),
    "extra_materials_Rh_vs_rc": (materials_rh_data, build_materials_rh),
    "extra_materials_mu_vs_rh": (materials_mu_data, build_materials_mu),
    "extra_materials_release": (materials_release_data, build_materials_release),
    "extra_materials_R_profiles": (materials_profile_data, build_materials_profiles),
    "extra_timeline_classic_quarter": (timeline_data, build_timeline),
    "extra_runaway": (runaway_data, build_runaway),
}


# data functions that share solved curves (see shared_curves): made in one process
TOGETHER = (
    (fig06_data, fig17_data, materials_rh_data),
    (runaway_data, materials_release_data),  # the same release loci
)
# the groups slowest first (as measured: 9 s down to 0.7 s on the 2-core machine), so
# that a pool's last tasks are short and its workers end together; the rest, each under
# 0.6 s, follow in the order of FIGURES
SLOW_FIRST = (
    runaway_data,  # with materials_release_data (TOGETHER)
    fig06_data,  # with fig17_data and materials_rh_data (TOGETHER)
    profiles_data,
    timeline_data,
    materials_mu_data,
    materials_profile_data,
)


def figure_groups(names=None) -> list[list[str]]:
    """The figures ``names`` (default: all of :data:`FIGURES`) in groups made in one
    process each: the figures of one data function, and those of data functions that
    share curves (:data:`TOGETHER`), so that no data set is solved twice. The groups of
    :data:`SLOW_FIRST` come first, the rest in the order of :data:`FIGURES`.

    Parameters
    ----------
    names : list of str, optional
        Keys of :data:`FIGURES`.

    Returns
    -------
    list of list of str
    """
    home = {fn: fns[0] for fns in TOGETHER for fn in fns}
    groups: dict = {}
    for name in names or FIGURES:
        data_fn = FIGURES[name][0]
        groups.setdefault(home.get(data_fn, data_fn), []).append(name)
    rank = {fn: k for k, fn in enumerate(SLOW_FIRST)}
    order = sorted(groups, key=lambda fn: rank.get(fn, len(rank)))  # stable: FIGURES order
    return [groups[fn] for fn in order]


def render_group(names):
    """Make the figures ``names`` in this process, each data set solved once: yields
    ``(name, png bytes, None)``, or ``(name, None, error)`` for a figure whose model
    failed (:class:`CtrtError`). Each figure is laid out once and drawn once.

    Parameters
    ----------
    names : list of str
        Keys of :data:`FIGURES`.

    Yields
    ------
    tuple
    """
    import io

    cache: dict = {}
    with shared_curves():  # a curve two figures draw is solved once
        for name in names:
            data_fn, build_fn = FIGURES[name]
            try:
                if data_fn not in cache:
                    cache[data_fn] = data_fn()
                fig = build_fn(cache[data_fn])
                freeze_layout(fig, DPI)
                buf = io.BytesIO()
                # zlib's fastest level: about 40 % less encoding time, a few % more bytes
                fig.savefig(buf, format="png", dpi=DPI, pil_kwargs={"compress_level": 1})
            except CtrtError as err:
                yield name, None, err
                continue
            yield name, buf.getvalue(), None


def _render_list(names):
    """:func:`render_group` as a list (a pool's task)."""
    return list(render_group(names))


def make_figures(out, names=None, log=None, on_error=None, workers: int = 1) -> list[Path]:
    """Write the figures ``names`` (default: all of :data:`FIGURES`) as ``out/NAME.png``;
    returns the paths written, in the order of ``names``. Data shared by several figures
    is computed once (the figures of one data function, and the curves two data
    functions both draw), and each figure is laid out once and drawn once, when it is
    saved. With ``workers > 1`` the groups of :func:`figure_groups` are made on a process
    pool; the files are the same, byte for byte.

    A model failure (:class:`CtrtError`) in one figure is passed to ``on_error(name,
    err)`` and the others are still made; without ``on_error`` it is raised.

    Parameters
    ----------
    out : str or Path
        The output folder.
    names : list of str, optional
        Keys of :data:`FIGURES`.
    log : callable, optional
        ``log(path)`` after each file.
    on_error : callable, optional
        ``on_error(name, err)``.
    workers : int
        Processes (1: all in this one).

    Returns
    -------
    list of Path
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    names = list(names or FIGURES)
    groups = figure_groups(names)
    written = []

    def keep(name, png, err):
        if err is not None:
            if on_error is None:
                raise err
            on_error(name, err)
            return
        p = atomic_write(out / f"{name}.png", lambda f: Path(f).write_bytes(png))
        written.append(p)
        if log:
            log(p)

    if workers <= 1 or len(groups) <= 1:
        for item in render_group(names):
            keep(*item)
        return written
    from concurrent.futures import ProcessPoolExecutor
    from concurrent.futures.process import BrokenProcessPool

    from .._pool import close, context, worker_init

    pool = ProcessPoolExecutor(
        min(workers, len(groups)), mp_context=context(), initializer=worker_init
    )
    done = False
    try:
        futs = {tuple(g): pool.submit(_render_list, g) for g in groups}
        made: dict = {}
        for name in names:  # written in the order asked, each as soon as it is made
            if name not in made:
                group = next(g for g in futs if name in g)
                made.update((n, (png, err)) for n, png, err in futs[group].result())
            keep(name, *made.pop(name))
        done = True
    except BrokenProcessPool:
        raise WorkerDiedError(
            f"a worker process died (killed, or out of memory): {len(written)} of "
            f"{len(names)} figures written, each whole (in {out}); "
            "run again, or with --workers 1"
        ) from None
    finally:  # an interrupt or a failure: the other figures stop now, not once made
        close(pool, now=not done)
    return written
