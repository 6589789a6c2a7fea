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


def readme_python_block():
    """The README's Python quick start: the first ```python block after '## Python'."""
    text = (SOURCE_DIR / "README.md").read_text()
    section = text[text.index("\n## Python"):]
    start = section.index("```python\n") + len("```python\n")
    return section[start:section.index("```", start)]


def test_readme_quick_start_runs_as_written(tmp_path):
    # Run from a folder that sees the repository's examples/ and robots/ under the README's
    # relative paths, so that its tau.png lands in the temporary folder, not in the sources.
    for name in ("examples", "robots"):
        (tmp_path / name).symlink_to(SOURCE_DIR / name)
    script = tmp_path / "quick_start.py"
    script.write_text(readme_python_block())
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                          env=env, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("solved "), done.stdout
    assert (tmp_path / "tau.png").stat().st_size > 5_000
