"""run and resume raise, for bad input and failures, exceptions carrying granular-sim's messages."""
import fcntl
import os

import pytest

import granular_solids as gs
from conftest import GOLDEN, SIM, cli


def test_a_run_directory_that_holds_a_run_is_refused_with_the_command_lines_message(cli_run, tmp_path):
    code, _, message = cli(SIM, "run", GOLDEN, "--out", cli_run, "--quiet", check=False)
    assert code == 2
    with pytest.raises(gs.UsageError) as e:
        gs.run(GOLDEN, cli_run)
    assert str(e.value) == message and "granular-sim resume" in message


def test_resuming_what_is_not_a_run_is_refused_with_the_command_lines_message(tmp_path):
    code, _, message = cli(SIM, "resume", tmp_path, "--quiet", check=False)
    assert code == 2
    with pytest.raises(gs.UsageError) as e:
        gs.resume(tmp_path)
    assert str(e.value) == message


def test_a_run_written_by_another_process_is_busy(cli_run, tmp_path):
    lock = cli_run / "writer.lock"
    with open(lock, "w") as f:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        f.write("pid 1 on the test since now\n")
        f.flush()
        code, _, message = cli(SIM, "resume", cli_run, "--quiet", check=False)
        assert code == 2 and "pid 1 on the test" in message
        with pytest.raises(gs.RunBusy) as e:
            gs.resume(cli_run)
        assert str(e.value) == message and isinstance(e.value, gs.UsageError)
    os.remove(lock)


def test_a_refused_packing_file_raises_the_command_lines_message(tmp_path):
    packing = tmp_path / "packing.csv"
    packing.write_text("x,y,r\n0.1,0.5,0.02\n0.1,0.02abc,0.02\n")
    cfg = gs.Config.load(GOLDEN)
    cfg["packing.file"] = packing
    config = tmp_path / "c.toml"
    config.write_text(cfg.to_toml())
    code, _, message = cli(SIM, "run", config, "--out", tmp_path / "cli", "--quiet", check=False)
    assert code == 2 and "packing.csv:3" in message
    with pytest.raises(gs.PackingError) as e:
        gs.run(cfg, tmp_path / "py")
    assert str(e.value) == message and not (tmp_path / "py").exists()


def test_a_bad_configuration_is_refused_before_anything_is_written(tmp_path):
    cfg = gs.Config({"packing.grains": 5000})
    with pytest.raises(gs.ConfigError, match="do not fit"):
        gs.run(cfg, tmp_path / "py")
    assert not (tmp_path / "py").exists()
    with pytest.raises(gs.UsageError, match="threads = 0"):
        gs.run(GOLDEN, tmp_path / "py", threads=0)


def test_a_failing_run_raises_run_failed_with_the_command_lines_message(tmp_path):
    cfg = gs.Config.load(GOLDEN)
    cfg["packing.max_initial_overlap"] = 0.0
    cfg["safety.max_overlap"] = 1e-4  # reached during compaction
    config = tmp_path / "c.toml"
    config.write_text(cfg.to_toml())
    code, _, message = cli(SIM, "run", config, "--out", tmp_path / "cli", "--quiet", check=False)
    assert code == 1 and message.startswith("run failed at step")
    with pytest.raises(gs.RunFailed) as e:
        gs.run(cfg, tmp_path / "py")
    assert str(e.value) == message.replace(str(tmp_path / "cli"), str(tmp_path / "py"))
    assert e.value.step > 0 and "overlap" in e.value.reason
