"""Fixtures of the granular_solids tests (run by ctest: python/CMakeLists.txt). The package is
imported from the build tree (PYTHONPATH), and the command-line programs beside it are the
reference: GS_BUILD_DIR and GS_SOURCE_DIR come from ctest."""
import os
import subprocess
from pathlib import Path

import pytest

BUILD = Path(os.environ.get("GS_BUILD_DIR", Path(__file__).resolve().parents[2] / "build"))
SOURCE = Path(os.environ.get("GS_SOURCE_DIR", Path(__file__).resolve().parents[2]))
SIM = BUILD / "app" / "granular-sim"
ANALYZE = BUILD / "analyzer" / "granular-analyze"
# The golden runs' configuration: 200 grains, three short cycles, about a second.
GOLDEN = SOURCE / "tests" / "data" / "golden.toml"


def cli(program, *args, check=True):
    """Runs a command-line program; returns (exit code, stdout, the message of stderr without the
    program's prefix)."""
    p = subprocess.run([str(program), *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"{program.name} {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
    message = p.stderr.strip()
    for prefix in ("granular-sim: ", "granular-analyze: bad input: ", "granular-analyze: "):
        if message.startswith(prefix):
            message = message[len(prefix):]
            break
    return p.returncode, p.stdout, message


def journal_digests(run_dir):
    import json
    return [(e["event"], e.get("checkpoint"), e["digest"])
            for e in map(json.loads, open(Path(run_dir) / "journal.jsonl")) if "digest" in e]


@pytest.fixture(scope="session")
def cli_run(tmp_path_factory):
    """The golden configuration run to its end by granular-sim run."""
    out = tmp_path_factory.mktemp("cli") / "run"
    cli(SIM, "run", GOLDEN, "--out", out, "--quiet")
    return out
