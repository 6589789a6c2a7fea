"""examples/python/: both scripts run as written (small versions) and draw their figures."""

import os
import subprocess
import sys

from conftest import SOURCE_DIR

EXAMPLES = SOURCE_DIR / "examples" / "python"


def run_example(name, *args):
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)],
                          capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_fig8_plots_energy_and_eta_against_height(tmp_path):
    figure = tmp_path / "fig8.png"
    out = run_example("fig8_energy_eta.py", "--knots", "15", "--values", "0.4:0.8:0.2",
                      "--sweep-dir", tmp_path / "sweep", "-o", figure)
    assert "3 of 3 points solved" in out and "least eta" in out
    assert figure.stat().st_size > 10_000
    assert (tmp_path / "sweep" / "sweep.csv").exists()


def test_gear_ratio_scan_plots_the_height_against_the_ratio(tmp_path):
    figure = tmp_path / "gear.png"
    out = run_example("gear_ratio_scan.py", "--ratios", "20,24,28", "-o", figure)
    assert out.count("solved") == 3 and "highest jump" in out
    assert figure.stat().st_size > 10_000
