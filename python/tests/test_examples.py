"""python/examples run as a user runs them; Figure 7a's curve against `dtplan catch` on the same
configuration (its P(F<=k "unsafe") for k = 1..K)."""
import os
import subprocess
import sys

from conftest import CONFIGS, SOURCE

EXAMPLES = SOURCE / "python" / "examples"


def run(script, *args, cwd):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    p = subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)], capture_output=True, text=True,
                       cwd=cwd, env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    return p


def test_solve_and_simulate(data, tmp_path):
    out = run("solve_and_simulate.py", data / "tiger.pomdp", 200, cwd=tmp_path).stdout
    assert "sarsop: gap_reached" in out and "simulated: 200 episodes" in out and out.count("step ") == 5


def test_figure7a_equals_dtplan_catch(cli, tmp_path):
    p = run("figure7a.py", tmp_path / "fig7a.png", cwd=tmp_path)
    rows = [line.split(",") for line in p.stdout.splitlines()[1:]]
    curve = {int(k): float(v) for k, sigma, v in rows if sigma == "1"}
    report = cli.json("catch", CONFIGS / "fig6_arm_s1.json", "--out", tmp_path, "--episodes", "10",
                      "--model-files", "none", "--steps", "20", "--no-repair")
    for k in (1, 5, 8, 10, 15, 20):
        assert curve[k] == report["p_collision_by_steps"][k - 1]
    try:
        import matplotlib  # noqa: F401

        assert (tmp_path / "fig7a.png").stat().st_size > 0
    except ImportError:
        assert "no plot drawn" in p.stderr
