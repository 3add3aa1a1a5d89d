"""Captions wrapped to the figure's width: the lines of the plain rule (add words while
the line fits, at least one word a line), found with fewer measurements."""

import pytest

from ctrt_sim.output import _mpl
from ctrt_sim.output._mpl import _words, blank, text_width, wrap


def _one_word_at_a_time(fig, text, fontsize, frac=0.97, **font):
    room = frac * fig.get_figwidth() * 72
    out = []
    for para in text.split("\n"):
        line = ""
        for w in _words(para):
            trial = f"{line} {w}" if line else w
            if line and text_width(trial, fontsize, **font) > room:
                out.append(line)
                line = w
            else:
                line = trial
        out.append(line)
    return "\n".join(out)


TEXTS = [
    "cf. paper Fig. 8: Hookean model, r_m = 1.2; magnitudes, T0 = 4 G h0; T_r vanishes at "
    "the hole and equals T_ext at the rim. " * 3,
    "i " * 300 + "W" * 30 + " mmmm " * 40,  # narrow and wide letters: the guess is off
    "averyveryverylongwordthatdoesnotfitonaline short $\\mu_c = \\mu_s$ a = b then more",
    "two\n\nparagraphs, the second a little longer than the first one is\n",
    "",
    "   ",
]


@pytest.mark.parametrize("width", [1.5, 4.0, 9.0])
@pytest.mark.parametrize("text", TEXTS)
def test_the_lines_are_those_of_adding_one_word_at_a_time(text, width):
    fig = blank((width, 3.0))
    for font in ({}, {"style": "italic"}):
        assert wrap(fig, text, 8.0, **font) == _one_word_at_a_time(fig, text, 8.0, **font)


def test_a_long_caption_takes_a_few_measurements_a_line(monkeypatch):
    calls = []

    def counted(s, fontsize, **font):
        calls.append(s)
        return text_width(s, fontsize, **font)

    monkeypatch.setattr(_mpl, "text_width", counted)
    text = TEXTS[0] * 2
    lines = wrap(blank((6.4, 4.8)), text, 8.0).split("\n")
    assert len(lines) >= 6
    assert len(calls) <= 3 * len(lines) < len(_words(text))
