"""The push profile: values, step index, exact first crossing."""

import pytest

from ctrt_sim.sim.push import Push


def make():
    return Push.from_steps(
        [{"ramp_to": 0.2, "duration": 2.0}, {"hold": 1.0}, {"ramp_to": 0.0, "duration": 1.0}]
    )


def test_values_and_steps():
    p = make()
    assert p.duration == 4.0 and p.peak == 0.2
    assert p.T_ext(0.0) == 0.0 and p.T_ext(1.0) == pytest.approx(0.1)
    assert p.T_ext(2.5) == pytest.approx(0.2) and p.T_ext(3.5) == pytest.approx(0.1)
    assert [p.step_at(t) for t in (0.5, 2.5, 3.5)] == [0, 1, 2]


def test_first_reach_is_exact_and_grid_free():
    p = make()
    level = 0.123456789
    for t_to in (1.3, 1.5, 2.0, 3.9):
        assert p.first_reach(level, 0.0, t_to) == pytest.approx(level / 0.1, abs=1e-14)
    assert p.first_reach(level, 0.0, 1.2) is None
    assert p.first_reach(0.3, 0.0, 4.0) is None  # never reached


def test_start_value():
    p = Push.from_steps([{"ramp_to": 0.1, "duration": 1.0}], start=0.05)
    assert p.T_ext(0.0) == 0.05 and p.T_ext(0.5) == pytest.approx(0.075)


def test_first_exceed_on_the_profile_not_on_samples():
    # a peak between output times: the onset is on the profile (any dt)
    p = Push.from_steps([{"ramp_to": 0.1425, "duration": 0.505}, {"ramp_to": 0.0, "duration": 0.5}])
    t = p.first_exceed(0.14183, 0.0)
    assert t == pytest.approx(0.14183 / 0.1425 * 0.505, abs=1e-14)
    assert p.first_exceed(0.1426, 0.0) is None  # never above the peak
    assert p.first_exceed(0.14183, 0.6) is None  # falling after the peak


def test_first_exceed_holds_at_the_level_and_slips_on_the_rise():
    p = Push.from_steps(
        [{"ramp_to": 0.1, "duration": 1.0}, {"hold": 1.0}, {"ramp_to": 0.2, "duration": 1.0}]
    )
    assert p.first_exceed(0.1, 0.5) == pytest.approx(2.0)  # the hold at the level does not slip
    assert p.first_exceed(0.1, 1.0) == pytest.approx(2.0)
    assert p.first_exceed(0.05, 0.9) == pytest.approx(0.9)  # already above
    start = Push.from_steps([{"hold": 1.0}], start=0.15)
    assert start.first_exceed(0.14, 0.0) == 0.0  # a push that starts above slips at t = 0


def test_rise_end():
    p = Push.from_steps(
        [
            {"ramp_to": 0.1, "duration": 1.0},
            {"ramp_to": 0.2, "duration": 1.0},
            {"hold": 1.0},
            {"ramp_to": 0.0, "duration": 1.0},
        ]
    )
    assert p.rise_end(0.3) == pytest.approx(2.0)  # across two rising ramps
    assert p.rise_end(1.0) == pytest.approx(2.0)
    assert p.rise_end(2.0) == 2.0 and p.rise_end(2.5) == 2.5  # holding: no rise
