"""Shared fixtures: the repository's test data, the dtplan command-line tool built beside the
extension (its results are what the bindings are compared with), and scratch directories."""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("DTPLAN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
DATA = SOURCE / "tests" / "data"
CONFIGS = SOURCE / "examples" / "icub_catch" / "configs"


def _cli_path():
    env = os.environ.get("DTPLAN_CLI")
    return pathlib.Path(env) if env else None


@pytest.fixture(scope="session")
def data():
    return DATA


@pytest.fixture(scope="session")
def configs():
    return CONFIGS


class Cli:
    """Runs the dtplan tool; json() parses --json output, fails() returns the error line."""

    def __init__(self, path):
        self.path = path

    def run(self, *args, check=True):
        p = subprocess.run([str(self.path), *map(str, args)], capture_output=True, text=True)
        if check and p.returncode not in (0, 1):
            raise AssertionError(f"dtplan {' '.join(map(str, args))} failed ({p.returncode}): {p.stderr}")
        return p

    def json(self, *args):
        return json.loads(self.run(*args, "--json").stdout)

    def error(self, *args):
        p = self.run(*args, check=False)
        assert p.returncode == 2, p
        line = p.stderr.strip().splitlines()[-1]
        prefix = "dtplan: error: "
        assert line.startswith(prefix), line
        return line[len(prefix):]


@pytest.fixture(scope="session")
def cli():
    path = _cli_path()
    if path is None or not path.exists():
        pytest.skip("the dtplan command-line tool is not built (DTPLAN_CLI unset): nothing to compare with")
    return Cli(path)


@pytest.fixture(scope="session")
def benchmark_data():
    """The shared benchmark models; a test that needs them is skipped without them, and fails
    instead under DTPLAN_REQUIRE_BENCHMARK_DATA (as the C++ tests do)."""
    d = os.environ.get("DTPLAN_BENCHMARK_DATA", "")
    if d and pathlib.Path(d).is_dir():
        return pathlib.Path(d)
    if os.environ.get("DTPLAN_REQUIRE_BENCHMARK_DATA"):
        pytest.fail("benchmark data required (DTPLAN_REQUIRE_BENCHMARK_DATA) but DTPLAN_BENCHMARK_DATA is missing")
    pytest.skip("no benchmark data (DTPLAN_BENCHMARK_DATA)")
