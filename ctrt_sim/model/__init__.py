"""The physics: materials, the capstan criterion and the equilibrium of the pocket.

Layer 1 of ctrt-sim (it imports nothing from the layers above). Read in the
paper's order: :mod:`materials` (Eqs. 1, 5, 21), :mod:`hookean` (Table 1,
Eqs. 8-18), :mod:`shooting` (the Euler-Lagrange equation for any material,
Eq. 22), :mod:`capstan` (Eqs. 16-18, 25), :mod:`equilibrium` and :mod:`batch`
(the public solves).
"""
