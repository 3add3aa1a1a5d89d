"""
One state of the pocket
=======================

The equilibrium of a neo-Hookean sheet with the coin's edge at material radius
``r_c = 0.4`` under an edge tension ``T_ext = 0.1 T0``: the hole, the friction the pocket
needs, and the deformed radius ``R(r)`` in the three regions.
"""

import matplotlib.pyplot as plt

import ctrt_sim as cs

e = cs.equilibrium(0.4, 0.1)
print(e)
print(f"mu_c = {e.mu_c:.4f}: the pocket holds while mu_s >= mu_c")
print(f"release at T_ext = {cs.release_tension(0.4, 0.6):.4f} T0 for mu_s = 0.6")

p = e.profile(100)
fig, ax = plt.subplots(figsize=(6, 3.6))
for k in (1, 2, 3):
    sel = p.region == k
    ax.plot(p.r[sel], p.R[sel], label=f"region {k}")
ax.set(xlabel="material radius r / R_c", ylabel="deformed radius R / R_c")
ax.legend()
ax.set_title("R(r): on the coin, under it, and out to the held edge")
fig.tight_layout()
