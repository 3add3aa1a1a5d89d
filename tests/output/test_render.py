"""The animation: GIF and MP4 decode, have the expected frames and size, and
the frames change through the cascade and the drop."""

import os
import subprocess
import sys

import numpy as np
import pytest
from conftest import ROOT, base_scene

from ctrt_sim import scene_from_dict, simulate
from ctrt_sim.output.render import N_DROP, _frames, render_animation


@pytest.fixture(scope="module")
def result():
    d = base_scene(
        push={"dt": 0.1, "steps": [{"ramp_to": 0.16, "duration": 1.6}]},
        output={"animation": "a.gif", "fps": 5},
    )
    return simulate(scene_from_dict(d), n_sub=12)


def _frames_of(path):
    import imageio.v3 as iio

    return iio.imread(path, index=None)


@pytest.mark.slow
@pytest.mark.parametrize("ext", ["gif", "mp4"])
def test_animation_decodes_with_expected_frames(result, tmp_path, ext):
    path = tmp_path / f"release.{ext}"
    render_animation(result, path, fps=5)
    fr = _frames_of(path)
    n_expected = len([i for i in _frames(result, 5) if result.rows[i]["phase"] != "ejected"])
    assert fr.shape[0] == n_expected + N_DROP
    assert fr.shape[1:3] == (400, 800)
    slip = [
        k
        for k, i in enumerate(i for i in _frames(result, 5) if result.rows[i]["phase"] != "ejected")
        if result.rows[i]["phase"] == "slip"
    ]
    assert len(slip) >= 10  # the cascade is shown in sub-states
    f = fr.astype(float)
    # consecutive cascade frames differ (the pocket opens), and so do drop frames
    for a, b in zip(slip, slip[1:], strict=False):
        assert np.abs(f[a] - f[b]).mean() > 0.01
    assert np.abs(f[-1] - f[-N_DROP]).mean() > 0.5


def test_animation_is_skipped_without_output_table():
    code = (
        "import sys; from ctrt_sim import scene_from_dict, simulate; "
        "from ctrt_sim.output.writers import write_run; import tempfile, conftest;"
        "r = simulate(scene_from_dict(conftest.base_scene()));"
        "write_run(r, tempfile.mkdtemp());"
        "assert 'matplotlib' not in sys.modules and 'imageio' not in sys.modules"
    )
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), str(ROOT / "tests")]))
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT, env=env)
