"""Every Python block of the README runs as pasted, from a folder outside the project,
after a plain install (here: the package as the tests import it)."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"  # the one file this test reads
BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def _blocks():
    return BLOCK.findall(README.read_text(encoding="utf-8"))


def test_the_readme_has_python_blocks():
    assert _blocks()


@pytest.mark.parametrize("k", range(len(_blocks())))
def test_every_python_block_runs_as_pasted_from_any_folder(k, tmp_path):
    import ctrt_sim

    env = dict(os.environ, PYTHONPATH=str(Path(ctrt_sim.__file__).parent.parent))
    p = subprocess.run(
        [sys.executable, "-c", _blocks()[k]],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip()  # it printed what the block promises
    assert not list(tmp_path.iterdir())  # and left nothing behind in the user's folder
