"""Design the trick: which stretch works for my coin and my rubber, and how sure it is.

A design file (:mod:`ctrt_sim.design.spec`) gives the coin, the rubber (any material,
its modulus and thickness), the friction and the goal (the largest pull the performer
gives, optionally the least pull that must not let go, a confidence), with uncertain
inputs (:mod:`ctrt_sim.design.values`). :func:`design` samples them and, for every
stretch ``r_c`` searched, estimates

- ``p_hold``: P(the pocket holds at rest), ``mu_s >= mu_rest(r_c)``;
- ``p_release``: P(it releases at a pull <= ``max_pull_N`` | it holds);
- ``p_ok``: both, and above ``min_pull_N`` when given;
- ``pull_N`` and ``T_release_N_per_m`` quantiles: the total pull on the held edge at
  release, ``T_ext 2 pi R(r_m) R_c`` (N), and the edge tension (N/m);
- ``ejects``: the share of releases whose first slip ends in ejection (not a re-stick or
  creep) for the sampled ``mu_k``;
- ``variance_share``: which input drives the spread of the pull;
- ``beyond_model``: True where the model has no answer at that stretch (a strongly
  softening material of the user's: its edge tension peaks before the fold vanishes, or
  ``mu_c`` at rest is negative); the entry's ``note`` says which, and its ``p_hold`` and
  ``p_ok`` are 0 (no sample counts as working there).

The method (:mod:`ctrt_sim.design.tables`, :mod:`ctrt_sim.design.compute`): per stretch
one batch solve over a grid in ``mu_s`` and a spline with a checked error bound, not one
solve per sample; the recommendation: :mod:`ctrt_sim.design.recommend`.
"""

from .run import DesignResult, design
from .spec import Design, design_from_dict, load_design

__all__ = ["Design", "DesignResult", "design", "design_from_dict", "load_design"]
