"""Fast text for the animation's moving labels: glyphs rasterised once, then pasted.

Text is the costliest thing to draw in a frame (every glyph is rasterised
again on every draw). :class:`SpriteText` renders each distinct string once
(or, for monospaced text, each distinct character once) on a small Agg canvas
and draws the cached bitmap as an image: identical pixels, a fraction of the
time. Public matplotlib API only (``RendererAgg.draw_text``, ``draw_image``).
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.artist import Artist
from matplotlib.backends.backend_agg import RendererAgg
from matplotlib.colors import to_rgba
from matplotlib.font_manager import FontProperties
from matplotlib.transforms import Bbox

PAD = 2  # pixels around a rasterised string


def _raster(s: str, prop, dpi: float):
    """Coverage (alpha, 0-255, first row on top) of one line ``s`` and its baseline row."""
    probe = RendererAgg(1, 1, dpi)
    w, h, d = probe.get_text_width_height_descent(s, prop, False)
    W, H = int(math.ceil(w)) + 2 * PAD, int(math.ceil(h)) + 2 * PAD
    r = RendererAgg(W, H, dpi)
    gc = r.new_gc()
    gc.set_foreground("k")
    base = PAD + h - d
    r.draw_text(gc, PAD, base, s, prop, 0.0, ismath=False, mtext=None)
    return np.asarray(r.buffer_rgba())[..., 3].copy(), base


def _paste(out, a, y0: int, x0: int) -> None:
    """Lay coverage ``a`` into ``out`` with its top-left corner at row ``y0``, column ``x0``."""
    top = max(y0, 0)
    sub = a[top - y0 : top - y0 + out.shape[0] - top, : out.shape[1] - x0]
    view = out[top : top + sub.shape[0], x0 : x0 + sub.shape[1]]
    np.maximum(view, sub, out=view)


class SpriteText(Artist):
    """A one- or multi-line text drawn from cached bitmaps.

    ``mono=True`` (a monospaced family) composes lines from per-character
    bitmaps, so that changing numbers cost no rasterising; otherwise whole
    strings are cached. Alignment ``ha`` (left, center, right) and ``va``
    (top, center, bottom) refer to the text's box.
    """

    def __init__(
        self,
        xy,
        text="",
        *,
        transform,
        size=10,
        color="k",
        weight="normal",
        mono=False,
        ha="left",
        va="top",
        clip=None,
        offset=(0, 0),
        background=None,
        zorder=10,
    ):
        super().__init__()
        family = "monospace" if mono else "sans-serif"
        self.prop = FontProperties(family=family, size=size, weight=weight)
        self.xy, self.text, self.mono, self.ha, self.va = xy, text, mono, ha, va
        self.color, self.clip, self.offset, self._cache = color, clip, offset, {}
        self.background = background
        self.set_transform(transform)
        self.set_animated(True)
        self.set_zorder(zorder)

    def set_text(self, s):
        self.text = s

    def get_text(self):
        return self.text

    def set_color(self, c):
        self.color = c

    def set_position(self, xy):
        self.xy = xy

    def set_ha(self, ha):
        self.ha = ha

    def set_va(self, va):
        self.va = va

    def _char(self, c, dpi):
        key = ("c", c, dpi)
        if key not in self._cache:
            self._cache[key] = _raster(c, self.prop, dpi) if c.strip() else None
        return self._cache[key]

    def _cell(self, dpi):
        key = ("cell", dpi)
        if key not in self._cache:
            a, base = _raster("Mgjy|()[]_", self.prop, dpi)
            probe = RendererAgg(1, 1, dpi)
            w = probe.get_text_width_height_descent("M" * 20, self.prop, False)[0] / 20
            line = self.prop.get_size_in_points() * dpi / 72 * 1.25
            self._cache[key] = (w, int(round(line)), a.shape[0], base)
        return self._cache[key]

    def _mono(self, dpi):
        w, line, h, base = self._cell(dpi)
        lines = self.text.split("\n")
        n = max(len(s) for s in lines)
        out = np.zeros((line * (len(lines) - 1) + h, int(math.ceil(w * n)) + 2 * PAD), np.uint8)
        for j, s in enumerate(lines):
            for i, c in enumerate(s):
                g = self._char(c, dpi)
                if g is None:
                    continue
                _paste(out, g[0], int(round(j * line + base - g[1])), int(round(i * w)))
        return out

    def _coverage(self, dpi):
        if self.mono:
            return self._mono(dpi)
        key = ("s", self.text, dpi)
        if key not in self._cache:
            lines = [_raster(s, self.prop, dpi)[0] for s in self.text.split("\n")]
            width = max(a.shape[1] for a in lines)
            self._cache[key] = np.concatenate(
                [np.pad(a, ((0, 0), (0, width - a.shape[1]))) for a in lines]
            )
        return self._cache[key]

    def _origin(self, a):
        x, y = self.get_transform().transform(self.xy)
        k = self.figure.dpi / 72
        x, y = x + self.offset[0] * k, y + self.offset[1] * k
        H, W = a.shape
        x -= {"left": PAD, "center": W / 2, "right": W - PAD}[self.ha]
        y -= {"top": H - PAD, "center": H / 2, "bottom": PAD, "baseline": PAD}[self.va]
        return int(round(x)), int(round(y)), W, H

    def get_window_extent(self, renderer=None):
        """The box of the drawn text (display pixels), without the padding."""
        if not self.text:
            return Bbox.from_bounds(0, 0, 0, 0)
        dpi = self.figure.dpi
        a = self._coverage(dpi)
        x, y, W, H = self._origin(a)
        return Bbox.from_bounds(x + PAD, y + PAD, W - 2 * PAD, H - 2 * PAD)

    def draw(self, renderer):
        if not self.get_visible() or not self.text:
            return
        a = self._coverage(renderer.dpi)
        x, y, W, H = self._origin(a)
        rgba = np.empty(a.shape + (4,), np.uint8)
        fg = np.array(to_rgba(self.color)[:3]) * 255
        if self.background is None:
            rgba[..., :3] = fg.round().astype(np.uint8)
            rgba[..., 3] = a
        else:  # opaque: the text on its own box
            bg = np.array(to_rgba(self.background)[:3]) * 255
            w = a[..., None] / 255.0
            rgba[..., :3] = (bg * (1 - w) + fg * w).round().astype(np.uint8)
            rgba[..., 3] = 255
        gc = renderer.new_gc()
        if self.clip is not None:
            gc.set_clip_rectangle(self.clip.bbox)
        renderer.draw_image(gc, x, y, rgba[::-1])
        gc.restore()
