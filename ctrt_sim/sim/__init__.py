"""The push simulator: the push profile, scenes, stick-slip events and the stepper.

Layer 2 of ctrt-sim (it builds on :mod:`ctrt_sim.model`): :mod:`push`
(``T_ext(t)``), :mod:`scene` (scene files), :mod:`cascade` (the quasi-static
slip at frozen tension), :mod:`slip` (the rate-dependent slip DAE for IDA),
:mod:`result` (events, rows, summary) and :mod:`stepper` (the run).
"""
