import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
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
