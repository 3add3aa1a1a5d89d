"""What a solve costs, counted in integrations (not timed): a looser tolerance buys
work, a warm start along a path saves it, T_max is cached, no final state is
integrated twice, and the vectorised tension-free stretch equals the scalar one."""

import numpy as np
import pytest

import ctrt_sim as cs
from ctrt_sim.model import _dop853, _general
from ctrt_sim.model import materials as mm
from ctrt_sim.model import shooting as sh

STATES = [(0.5, 0.1), (0.2, 0.1), (0.4, None)]  # None: 0.999 T_max


def _T(r_c, T):
    return 0.999 * cs.T_max(r_c, rtol=1e-12) if T is None else T


def _work(fn, what="rhs_evaluations"):
    """Right-hand-side evaluations (or integrations) of ``fn()`` from cold caches."""
    _general.clear_caches()
    c0 = _dop853.counts()[what]
    out = fn()
    return _dop853.counts()[what] - c0, out


@pytest.mark.parametrize("r_c, T", STATES)
def test_asking_for_less_accuracy_costs_less(r_c, T):
    T = _T(r_c, T)
    tight, e8 = _work(lambda: cs.equilibrium(r_c, T, rtol=1e-8))
    loose, e3 = _work(lambda: cs.equilibrium(r_c, T, rtol=1e-3))
    assert loose <= 0.6 * tight, (loose, tight)
    assert abs(e3.mu_c / e8.mu_c - 1) <= 1e-3  # and it is still within its tolerance


@pytest.mark.parametrize("mat", ["neo-hookean", mm.MooneyRivlin(0.1), mm.Gent(30.0)], ids=repr)
def test_a_warm_start_along_a_push_saves_integrations(mat):
    r_c, n = 0.4, 200  # about the stick phase of the classic push
    T_rel = cs.release_tension(r_c, 0.6, material=mat)
    Ts = [T_rel * (k + 1) / n for k in range(n - 1)]
    cold, ref = _work(lambda: [cs.equilibrium(r_c, T, material=mat) for T in Ts], "integrations")

    def path():  # a run owns its warm-start store (no state shared between runs)
        out, q, store = [], None, {}
        for T in Ts:
            out.append(cs.equilibrium(r_c, T, material=mat, q_guess=q, warm=store))
            q = out[-1].q
        return out

    warm, got = _work(path, "integrations")
    assert warm <= 0.5 * cold, (warm, cold)  # (at full accuracy each: the time is ~2/3)
    for a, b in zip(got, ref, strict=True):
        for k in ("r_h", "R_h", "mu_c"):
            assert getattr(a, k) == pytest.approx(getattr(b, k), rel=2e-8), k


def test_T_max_is_cached_per_material_and_tolerance():
    _general.clear_caches()
    a = cs.T_max(0.35, material=mm.MooneyRivlin(0.1))
    c0 = _dop853.counts()["integrations"]
    assert cs.T_max(0.35, material=mm.MooneyRivlin(0.1)) == a  # an equal material: cached
    assert _dop853.counts()["integrations"] == c0
    assert cs.T_max(0.35, material=mm.MooneyRivlin(0.2)) != a  # another one is not
    assert cs.T_max(0.35, material=mm.MooneyRivlin(0.1), rtol=1e-10) == pytest.approx(a, 1e-7)
    assert _dop853.counts()["integrations"] == c0 + 2


def test_the_final_state_is_not_integrated_again(monkeypatch):
    seen = []
    real = sh.region2

    def spy(mat, q, r_c, rtol, n_eval=0):
        seen.append((q, rtol))
        return real(mat, q, r_c, rtol, n_eval)

    monkeypatch.setattr(sh, "region2", spy)
    for r_c, T in STATES:
        seen.clear()
        cs.equilibrium(r_c, _T(r_c, T) if T else 0.1)
        assert len(seen) == len(set(seen)), seen
    for call in (
        lambda: cs.release_state(0.4, 0.6),
        lambda: cs.equilibrium_at_hole(0.4, 0.6),
        lambda: cs.equilibrium(0.4, 0.0),
    ):
        seen.clear()
        call()
        assert len(seen) == len(set(seen)), seen


@pytest.mark.parametrize(
    "mat", [mm.MooneyRivlin(0.1), mm.MooneyRivlin(2.0), mm.Gent(30.0), mm.Gent(3.0)], ids=repr
)
def test_vectorised_tension_free_stretch_equals_the_scalar_one(mat):
    b = np.concatenate([np.linspace(0.3, 8.0, 301), [0.05, 1.0, 40.0]])
    vec = mat.l1_free_vec(b)
    one = np.array([mat.l1_free(float(x)) for x in b])
    assert np.array_equal(np.isnan(vec), np.isnan(one))
    ok = np.isfinite(one)
    assert np.allclose(vec[ok], one[ok], rtol=1e-14, atol=0)
    w1 = mat.derivs(vec[ok], b[ok])[0]  # (nan where the stretch is past Gent's lock)
    assert np.nanmax(np.abs(w1)) < 1e-11
    assert vec.reshape(-1).shape == b.shape and mat.l1_free_vec(b.reshape(4, -1)).shape == (4, 76)


def test_a_batch_along_one_r_c_starts_from_a_fold_family(monkeypatch):
    """Many states at one r_c (a push's stick phase): first guesses from a fold family
    settle them in a few passes, as accurately as the Illinois iteration does."""
    from ctrt_sim.model import _general_batch as gb

    r_c, n = 0.4, 400
    T = np.linspace(0.0, 0.95 * cs.T_max(r_c), n)
    c0 = _dop853.counts()["batch_integrations"]
    fam = cs.equilibrium_batch(np.full(n, r_c), T)
    used = _dop853.counts()["batch_integrations"] - c0
    monkeypatch.setattr(gb, "FAMILY_SHARE", 0.0)  # no families: Illinois for every element
    c0 = _dop853.counts()["batch_integrations"]
    ill = cs.equilibrium_batch(np.full(n, r_c), T)
    assert used < _dop853.counts()["batch_integrations"] - c0
    for k in ("r_h", "R_h", "mu_c"):
        assert np.allclose(fam[k], ill[k], rtol=1e-8, atol=0, equal_nan=True), k
    for i in (1, n // 3, n - 1):
        e = cs.equilibrium(r_c, float(T[i]), rtol=1e-11)
        assert fam["mu_c"][i] == pytest.approx(e.mu_c, rel=1e-8)
