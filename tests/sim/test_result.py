"""What a run writes: every CSV cell a plain number, an empty cell or a documented word;
summary.json echoes the whole normalised scene, which reproduces the run."""

import csv
import json

import pytest
from conftest import SCENARIOS

from ctrt_sim import load_scene, scene_from_dict, simulate
from ctrt_sim.output.writers import summary_json
from ctrt_sim.sim.kinds import EVENT_KINDS, PHASES

SHIPPED = sorted(
    p
    for p in SCENARIOS.glob("*.toml")
    if "sweep" not in p.stem and not p.stem.startswith("design_")
)


@pytest.fixture(scope="module")
def runs():
    return {p.stem: simulate(load_scene(p)) for p in SHIPPED}


@pytest.mark.slow
def test_every_csv_cell_of_every_shipped_scene_is_a_number(runs, tmp_path):
    for name, res in runs.items():
        path = tmp_path / f"{name}.csv"
        res.to_csv(path)
        with open(path, newline="") as fh:
            rows = list(csv.DictReader(fh))
        assert rows, name
        for r in rows:
            for k, v in r.items():
                if k == "phase":
                    assert v in PHASES, (name, v)
                elif v != "":
                    float(v)  # raises on "np.float64(...)" or anything else
                    assert "np." not in v, (name, k, v)


@pytest.mark.slow
def test_the_summary_echoes_every_input_and_reproduces_the_run(runs):
    for name, res in runs.items():
        s = json.loads(summary_json(res))
        inputs = s["inputs"]
        assert {"sheet", "material", "friction", "push", "solver"} <= set(inputs), name
        assert inputs["push"]["steps"] and "dt" in inputs["push"] and "start" in inputs["push"]
        assert inputs["solver"]["rtol"] == res.scene.rtol
        assert ("slip" in inputs) == (res.scene.drag is not None)
        assert ("units" in inputs) == (res.scene.units is not None)
        again = simulate(scene_from_dict(json.loads(json.dumps(inputs))))
        assert [e.as_dict() for e in again.events] == [e.as_dict() for e in res.events], name
        assert set(s["event_counts"]) <= set(EVENT_KINDS)
        assert sum(s["event_counts"].values()) == len(res.events)
