"""jumpopt.design_study: a 2 x 2 grid against the CLI's study.csv, and its input errors."""

import csv

import pytest

import jumpopt
from conftest import MAX_HEIGHT, run_cli

VARY = ["gear_ratio=20,24", "link_length.tibia=0.18,0.2"]
# The same deterministic solves in one process: equal to the last bit but for the wall time.
TOLERANCE = 1e-9


def cli_rows(out):
    run_cli("study", MAX_HEIGHT, "--vary", VARY[0], "--vary", VARY[1], "--processes", "1",
            "--pareto", "simulated_apex:max,energy:min", "--no-report", "-o", out)
    with open(out / "study.csv") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def test_a_two_by_two_grid_equals_the_clis_study(tmp_path):
    theirs = cli_rows(tmp_path / "cli")
    ours = jumpopt.design_study(MAX_HEIGHT, vary=VARY, pareto="simulated_apex:max,energy:min",
                                output=tmp_path / "py")
    assert len(ours) == len(theirs) == 4
    for a, b in zip(ours, theirs):
        assert a["index"] == int(b["index"])
        assert a["parameters"] == {"gear_ratio": float(b["gear_ratio"]),
                                   "link_length.tibia": float(b["link_length.tibia"])}
        assert (a["status"], a["verification"], a["start"]) == \
               (b["status"], b["verification"], b["start"])
        assert a["pareto"] == (b["pareto"] == "1")
        for name in ["objective", "energy", "eta", "predicted_apex", "simulated_apex"]:
            assert a[name] == pytest.approx(float(b[name]), rel=TOLERANCE), name
    # The serpentine: the second axis turns back at the end of the first row.
    assert [tuple(r["parameters"].values()) for r in ours] == \
           [(20, 0.18), (20, 0.2), (24, 0.2), (24, 0.18)]


def test_bad_points_are_input_errors_naming_the_option():
    with pytest.raises(jumpopt.InputError, match="--vary"):
        jumpopt.design_study(MAX_HEIGHT, vary=["no_such_parameter=1,2"])
    with pytest.raises(jumpopt.InputError, match="--box"):
        jumpopt.design_study(MAX_HEIGHT, sample=3, box=["gear_ratio=30:20"])
