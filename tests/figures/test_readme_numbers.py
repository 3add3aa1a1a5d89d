"""The physics page of the docs states Fig. 15's numbers as the figure computes them
(never typed apart from the data): the largest Hookean / neo-Hookean difference of R_h
on the trick's range 0.2 <= r_c <= 0.5, and the r_c below which it exceeds the paper's
20 %."""

from conftest import ROOT

from ctrt_sim.figures.data import fig15_data


def test_the_docs_state_fig15_numbers_from_the_data():
    d = fig15_data()
    text = (ROOT / "docs" / "physics.md").read_text()
    largest = f"{100 * d['max_diff_band']:.1f} %"
    cross = f"{d['r_c_cross']:.3f}"
    assert largest in text, f"docs/physics.md should state the largest difference as {largest!r}"
    assert cross in text, f"docs/physics.md should state the 20 % crossing at r_c = {cross}"
