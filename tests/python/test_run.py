"""run and resume are granular-sim's runner: the same checkpoints, bit for bit, for the same
configuration; a stop (max_cycles, an exception in the progress function, Ctrl-C) is clean and
resumable, and the resumed run ends with the digests of a run that never stopped."""
import filecmp
import json
import os
import signal
import subprocess
import sys
import textwrap

import pytest

import granular_solids as gs
from conftest import BUILD, GOLDEN, SIM, cli, journal_digests


def checkpoint_files(run_dir):
    return sorted(p.name for p in (run_dir / "checkpoints").iterdir())


def last_event(run_dir):
    return json.loads((run_dir / "journal.jsonl").read_text().splitlines()[-1])


def test_python_writes_the_command_lines_checkpoints_byte_for_byte(cli_run, tmp_path):
    run = gs.run(GOLDEN, tmp_path / "py")
    assert run.finished and run.cycles == [0, 1, 2, 3]
    assert journal_digests(run.path) == journal_digests(cli_run)
    assert checkpoint_files(run.path) == checkpoint_files(cli_run)
    for name in checkpoint_files(cli_run):
        assert filecmp.cmp(cli_run / "checkpoints" / name, run.path / "checkpoints" / name, shallow=False), name
    assert (run.path / "run.toml").read_text() == (cli_run / "run.toml").read_text()
    assert [e["event"] for e in run.events] == [json.loads(line)["event"] for line in open(cli_run / "journal.jsonl")]


def test_a_config_object_and_threads_give_the_same_run(cli_run, tmp_path):
    cfg = gs.Config.load(GOLDEN)
    run = gs.run(cfg, tmp_path / "py", threads=2)
    assert journal_digests(run.path) == journal_digests(cli_run)


def test_max_cycles_stops_and_resume_ends_bit_identical(cli_run, tmp_path):
    out = tmp_path / "py"
    run = gs.run(GOLDEN, out, max_cycles=1)
    assert not run.finished and run.cycles == [0, 1]
    stopped = last_event(out)
    assert stopped["event"] == "run_stopped" and stopped["reason"] == "--max-cycles"
    run = gs.resume(out)
    assert run.finished and journal_digests(out) == [d for d in journal_digests(cli_run)]
    again = gs.resume(out)  # a finished run is left as it is
    assert again.finished and journal_digests(out) == journal_digests(cli_run)


def test_progress_reports_every_phase_in_order(tmp_path):
    seen = []
    gs.run(GOLDEN, tmp_path / "py", progress=seen.append)
    phases = [p.phase for p in seen]
    assert phases[0] == "compaction" and "relaxation" in phases and phases[-1] == "unloading"
    assert [p.cycle for p in seen if p.phase == "loading"][-1] == 3
    steps = [p.step for p in seen]
    assert steps == sorted(steps)
    assert all(0.0 <= p.fraction <= 1.0 for p in seen)
    assert max(p.sigma_yy for p in seen) > 1e8  # Pa, the peaks of the cycles


class Enough(Exception):
    pass


@pytest.mark.parametrize("where", ["compaction", "cycle 2"])
def test_an_exception_in_progress_stops_cleanly_and_the_run_resumes_bit_identical(cli_run, tmp_path, where):
    out = tmp_path / "py"

    def progress(p):
        if (where == "compaction" and p.phase == "compaction") or (where == "cycle 2" and p.cycle == 2
                                                                  and p.phase == "unloading"):
            raise Enough(where)

    with pytest.raises(Enough) as e:
        gs.run(GOLDEN, out, progress=progress)
    assert any("resume" in note for note in getattr(e.value, "__notes__", [str(out)]))
    stop = last_event(out)
    assert stop["event"] == "run_stopped" and stop["reason"] == "interrupted"
    if where == "compaction":
        assert stop["checkpoint"] == "none" and stop["cycle"] == -1
    else:
        assert stop["checkpoint"] == "checkpoints/cycle-0001.h5" and stop["cycle"] == 1
    assert not (out / "writer.lock").exists()
    assert not [f for f in checkpoint_files(out) if f.endswith(".tmp")]
    gs.resume(out)
    assert journal_digests(out) == journal_digests(cli_run)


def test_reading_a_checkpoint_inside_the_runs_progress_is_refused_and_stops_it(tmp_path):
    out = tmp_path / "py"

    def progress(p):
        if (out / "checkpoints" / "cycle-0000.h5").exists():  # written in the background, renamed into place
            gs.open_run(out).checkpoint(0)

    with pytest.raises(gs.UsageError, match="not thread-safe"):
        gs.run(GOLDEN, out, progress=progress)
    assert last_event(out)["reason"] == "interrupted"


# A run in a process of its own, slow enough (about a second per cycle: a tenth of the golden
# strain rate, held constant) to be interrupted in the middle of cycle 2: SIGINT arrives while
# the step loop runs without the GIL.
CHILD = textwrap.dedent("""
    import sys
    import granular_solids as gs
    cfg = gs.Config.load(sys.argv[1])
    cfg["loading.inertial_number"] = 1e-4
    cfg["loading.rate_control"] = "constant"
    told = False
    def progress(p):
        global told
        if p.cycle == 2 and not told:
            print("cycle 2", flush=True)
            told = True
    try:
        gs.run(cfg, sys.argv[2], progress=progress)
    except KeyboardInterrupt as e:
        print("KeyboardInterrupt", *getattr(e, "__notes__", []), flush=True)
        sys.exit(3)
    print("finished", flush=True)
""")


def test_ctrl_c_ends_the_run_at_a_clean_point_and_it_resumes_bit_identical(tmp_path):
    out = tmp_path / "py"
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(GOLDEN), str(out)], stdout=subprocess.PIPE, text=True,
                             env=os.environ)
    assert child.stdout.readline().strip() == "cycle 2"
    child.send_signal(signal.SIGINT)
    rest, _ = child.communicate(timeout=120)
    assert child.returncode == 3, rest
    assert rest.startswith("KeyboardInterrupt") and f"granular_solids.resume('{out}')" in rest
    stop = last_event(out)
    assert stop["event"] == "run_stopped" and stop["reason"] == "interrupted" and stop["cycle"] == 1
    assert stop["checkpoint"] == "checkpoints/cycle-0001.h5"
    assert not (out / "writer.lock").exists()
    gs.resume(out)
    # The same configuration never interrupted, by the command line.
    reference = tmp_path / "cli"
    cfg = gs.Config.load(GOLDEN)
    cfg["loading.inertial_number"] = 1e-4
    cfg["loading.rate_control"] = "constant"
    (tmp_path / "slow.toml").write_text(cfg.to_toml())
    cli(SIM, "run", tmp_path / "slow.toml", "--out", reference, "--quiet")
    assert journal_digests(out) == journal_digests(reference)
