"""
When does the pocket let go?
============================

The release tension (the edge tension at which ``mu_c`` reaches ``mu_s``) against the
stretch on the coin, for every shipped material, with the batch solver: many states at
once.
"""

import matplotlib.pyplot as plt
import numpy as np

import ctrt_sim as cs

r_c = np.linspace(0.3, 0.6, 16)
fig, ax = plt.subplots(figsize=(6, 3.6))
for name in ("hookean", "neo-hookean", "mooney-rivlin", "gent"):
    T = cs.release_tension_batch(r_c, np.full_like(r_c, 0.8), material=name)["T_release"]
    ax.plot(r_c, T, "o-", ms=3, label=name)
    print(f"{name:14s} release at r_c = 0.4: {np.interp(0.4, r_c, T):.4f} T0")
ax.set(xlabel="r_c (material radius on the coin's edge)", ylabel="release T_ext / T0")
ax.set_title("mu_s = 0.8")
ax.legend()
fig.tight_layout()
