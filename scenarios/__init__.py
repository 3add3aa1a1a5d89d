"""The scenes and sweeps shipped with ctrt-sim (installed as ``ctrt_sim.scenarios``)."""
