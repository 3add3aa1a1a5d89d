import pathlib
import signal

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]


def sigint_as_at_a_terminal():
    """``preexec_fn`` of a command a test sends Ctrl-C (SIGINT) to: SIGINT takes its default
    action in it, as at a terminal, also when the suite runs in the background (a shell
    starts a background job with SIGINT ignored, and Python keeps an inherited ignore)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


SCENARIOS = ROOT / "scenarios"


@pytest.fixture
def scenarios():
    return SCENARIOS


def base_scene(**over):
    """A small scene dict (what tomllib returns) for tests; override tables by keyword."""
    d = {
        "scene": {"name": "test"},
        "sheet": {"r_c": 0.4},
        "material": {"model": "neo-hookean"},
        "friction": {"static": 0.6, "kinetic": 0.45},
        "push": {"dt": 0.02, "steps": [{"ramp_to": 0.16, "duration": 1.6}]},
    }
    for k, v in over.items():
        if v is None:
            d.pop(k, None)
        else:
            d[k] = v
    return d


@pytest.fixture(scope="session")
def installed_copy(tmp_path_factory):
    """ctrt-sim installed the plain way (``pip install .``, not editable) into its own
    folder, and an empty working folder elsewhere: ``(run, workdir)`` where
    ``run(*args)`` runs ``python -m ctrt_sim ARGS`` on that copy."""
    import os
    import shutil
    import subprocess
    import sys

    base = tmp_path_factory.mktemp("plain-install")
    src, site, work = base / "src", base / "site", base / "elsewhere"
    work.mkdir()
    # build from a copy, so that the build leaves nothing behind in the source tree
    for name in ("ctrt_sim", "scenarios"):
        shutil.copytree(ROOT / name, src / name, ignore=shutil.ignore_patterns("__pycache__"))
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, src / name)
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "-q",
            "--no-deps",
            "--target",
            str(site),
            str(src),
        ],
        check=True,
        capture_output=True,
    )
    env = dict(os.environ, PYTHONPATH=str(site))
    where = subprocess.run(
        [sys.executable, "-c", "import ctrt_sim; print(ctrt_sim.__file__)"],
        cwd=work,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert where.startswith(str(site)), where  # the installed copy, not the source tree

    def run(*args):
        return subprocess.run(
            [sys.executable, "-m", "ctrt_sim", *args],
            cwd=work,
            env=env,
            capture_output=True,
            text=True,
        )

    return run, work
