"""The ejection share against the simulator: for a strain-stiffening sheet at strong
stretch the first slip re-sticks or creeps for a large mu_k / mu_s and ejects for a small
one; the design's rule must say what a simulated push does."""

import numpy as np
import pytest

import ctrt_sim as cs
from ctrt_sim.design.tables import build_tables
from ctrt_sim.sim.kinds import EventKind

MAT = cs.get_material("mooney-rivlin", C01_over_C10=0.1)
R_C = 0.15


def _first_slip_ejects(mu_s, mu_k):
    T_rel = cs.release_tension(R_C, mu_s, material=MAT)
    sc = cs.scene_from_dict(
        {
            "sheet": {"r_c": R_C},
            "material": {"model": "mooney-rivlin", "C01_over_C10": 0.1},
            "friction": {"static": mu_s, "kinetic": mu_k},
            "push": {"dt": 0.05, "steps": [{"ramp_to": 1.02 * T_rel, "duration": 1.0}]},
        }
    )
    ev = [e.kind for e in cs.simulate(sc).events]
    assert ev and ev[0] in (EventKind.SLIP_START, EventKind.CREEP_START)
    return ev[0] is EventKind.SLIP_START and ev[1] is EventKind.EJECTION


@pytest.mark.slow
def test_the_ejection_rule_says_what_the_simulator_does():
    (st,) = build_tables([R_C], 0.51, 0.7, MAT, 1.2, 1e-8)
    assert st.eject_rho.min() < 0.95  # there is a falling branch to find
    rng = np.random.default_rng(5)
    mu = rng.uniform(0.51, 0.7, 40)
    kr = rng.uniform(0.75, 1.0, 40)
    s = np.sqrt(mu - st.mu_rest)
    rho = np.interp(s, st.eject_s, st.eject_rho)
    far = np.abs(kr - rho) > 0.01  # the rule is linear in s between its points
    checked = both = 0
    for m, k, r in zip(mu[far][:14], kr[far][:14], rho[far][:14], strict=True):
        predicted = k < r
        assert _first_slip_ejects(m, k * m) == predicted, (m, k, r)
        checked += 1
        both += predicted
    assert checked >= 10 and 0 < both < checked  # both outcomes were tested


def test_neo_hookean_releases_always_eject():
    (st,) = build_tables([0.3], 0.3, 1.2, cs.get_material("neo-hookean"), 1.2, 1e-8)
    assert np.all(st.eject_rho > 1.0)
