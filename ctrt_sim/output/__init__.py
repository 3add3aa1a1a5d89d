"""Writing what a run produces: the atomic writer, the animation and small plots.

Layer 3 of ctrt-sim. matplotlib and imageio are imported only by :mod:`render`
and :mod:`plots`, and only when something is drawn.
"""
