"""Writing the animation's frames: a GIF with one shared palette, or an MP4.

Frames are RGBA (or RGB) arrays with a duration each (ms). The GIF gets one palette,
built once from a few sample frames (median cut plus the most frequent colours kept
exactly), and every frame is
mapped to it without dithering, so flat colours stay flat and the file small;
:func:`palette_error` measures what the mapping costs. The MP4 has a constant
frame rate: a frame is repeated for as long as it is shown.
"""

from __future__ import annotations

import numpy as np

MIN_GIF_MS = 20  # shorter GIF delays are shown as 100 ms by browsers
CLEAR = 255  # palette index of "unchanged since the last frame" (transparent)


def gif_delays(ms) -> list[int]:
    """Durations rounded to the GIF's 10 ms ticks without drift (each >= 20 ms)."""
    out, done, cum = [], 0, 0.0
    for m in ms:
        cum += m
        d = max(MIN_GIF_MS, int(round((cum - done) / 10.0)) * 10)
        out.append(d)
        done += d
    return out


def mp4_repeats(ms, fps: int) -> list[int]:
    """How many video frames each frame fills at ``fps`` (at least one, without drift)."""
    out, done, cum = [], 0, 0.0
    for m in ms:
        cum += m
        k = max(1, int(round(cum * fps / 1000.0)) - done)
        out.append(k)
        done += k
    return out


def _rgb(a):
    from PIL import Image

    return Image.fromarray(np.asarray(a)).convert("RGB")


def _box(c):
    """The 5-bit colour box of each RGB row of ``c``."""
    return (np.asarray(c).astype(int) >> 3) @ np.array([1024, 32, 1])


def palette(samples, exact: int = 16):
    """A 256-colour PIL palette image built from a list of sample frames.

    Median cut gives ``256 - exact`` colours; the ``exact`` most frequent colours
    of the samples (the background, the glass, the coin, the flat fills) are
    added exactly, so that large areas keep their colour. Index :data:`CLEAR`
    is left free: the GIF marks unchanged pixels with it.
    """
    from PIL import Image

    montage = np.concatenate([np.asarray(s)[::3, ::3, :3] for s in samples], axis=0)
    montage = np.ascontiguousarray(montage)
    cut = Image.fromarray(montage).quantize(
        colors=256 - exact, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE
    )
    cols = np.asarray(cut.getpalette()[: 3 * (256 - exact)], dtype=np.uint8).reshape(-1, 3)
    packed = montage.reshape(-1, 3).astype(np.int64) @ np.array([65536, 256, 1])
    vals, counts = np.unique(packed, return_counts=True)
    top = vals[np.argsort(counts)[::-1]]
    top = np.stack([top // 65536, top // 256 % 256, top % 256], axis=1).astype(np.uint8)
    # PIL maps a pixel through a cache of 5-bit colour boxes: one exact colour per box,
    # and no cut colour in a box that holds an exact one
    _, first = np.unique(_box(top[: 4 * exact]), return_index=True)
    top = top[np.sort(first)][:exact]
    cols = cols[~np.isin(_box(cols), _box(top))]
    full = np.concatenate([top, cols])[:CLEAR]
    full = np.concatenate([full, np.repeat(full[:1], 256 - len(full), axis=0)])
    pal = Image.new("P", (1, 1))
    pal.putpalette(full.ravel().tolist())  # the unused tail repeats colour 0 (never chosen)
    return pal


def quantize(rgb, pal):
    """One frame mapped to the shared palette (a PIL ``P`` image)."""
    from PIL import Image

    q = _rgb(rgb).quantize(palette=pal, dither=Image.Dither.NONE)
    a = np.asarray(q)
    if (a >= CLEAR).any():  # a tie with the repeated colour 0: use colour 0 itself
        a = np.where(a >= CLEAR, 0, a).astype(np.uint8)
        q = Image.fromarray(a, "P")
        q.putpalette(pal.getpalette())
    return q


def palette_error(rgb, pal) -> float:
    """Mean absolute colour error (0-255 per channel) of mapping ``rgb`` to ``pal``."""
    q = np.asarray(quantize(rgb, pal).convert("RGB"), dtype=float)
    return float(np.abs(q - np.asarray(rgb, dtype=float)[..., :3]).mean())


class GifWriter:
    """Collects palette frames and writes one looping GIF.

    After the first frame, pixels that did not change are written as the
    transparent index :data:`CLEAR` over the previous frame (disposal 1), which
    keeps the file small: most of a frame stays as it was.
    """

    def __init__(self, path, pal):
        self.path, self.pal, self.frames, self.ms, self.prev = str(path), pal, [], [], None

    def add(self, rgb, ms: float):
        from PIL import Image

        a = np.asarray(quantize(rgb, self.pal))
        d = a if self.prev is None else np.where(a == self.prev, CLEAR, a).astype(np.uint8)
        self.prev = a
        im = Image.fromarray(d, "P")
        im.putpalette(self.pal.getpalette())
        self.frames.append(im)
        self.ms.append(ms)

    def close(self):
        first, *rest = self.frames
        first.save(
            self.path,
            format="GIF",
            save_all=True,
            append_images=rest,
            duration=gif_delays(self.ms),
            loop=0,
            optimize=False,
            disposal=1,
            transparency=CLEAR,
        )


class Mp4Writer:
    """Streams frames to an H.264 MP4 at a constant ``fps``."""

    def __init__(self, path, fps: int):
        import imageio.v2 as iio

        self.fps, self.done, self.cum = fps, 0, 0.0
        self.w = iio.get_writer(
            str(path), format="FFMPEG", fps=fps, codec="libx264", quality=7, macro_block_size=16
        )

    def add(self, rgb, ms: float):
        self.cum += ms
        k = max(1, int(round(self.cum * self.fps / 1000.0)) - self.done)
        rgb = np.ascontiguousarray(np.asarray(rgb)[..., :3])
        for _ in range(k):
            self.w.append_data(rgb)
        self.done += k

    def close(self):
        self.w.close()
