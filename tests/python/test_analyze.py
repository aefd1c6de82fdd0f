"""analyze is granular-analyze's library: for the same run and options, the same scalars (value,
error, unit, meaning), the same tables and, written out, the same files byte for byte; bad
input raises the analyzer's message."""
import filecmp
import json
import math
import shutil

import pytest

import granular_solids as gs
from conftest import ANALYZE, cli


def files_under(d):
    return sorted(str(p.relative_to(d)) for p in d.rglob("*") if p.is_file())


OPTIONS = [({}, []),
           ({"cycle": 2, "tolerance": 0.01, "fit_window": (0.2, 0.9), "peak_window": 0.1},
            ["--cycle", "2", "--tolerance", "0.01", "--fit-window", "0.2", "0.9", "--peak-window", "0.1"])]


@pytest.mark.parametrize("kwargs,flags", OPTIONS, ids=["defaults", "options"])
def test_python_and_the_command_line_write_the_same_analysis(cli_run, tmp_path, kwargs, flags):
    cli(ANALYZE, cli_run, "--out", tmp_path / "cli", "--no-figures", *flags)
    a = gs.analyze(gs.open_run(cli_run), out=tmp_path / "py", **kwargs)
    assert files_under(tmp_path / "py") == files_under(tmp_path / "cli")
    for name in files_under(tmp_path / "cli"):
        assert filecmp.cmp(tmp_path / "cli" / name, tmp_path / "py" / name, shallow=False), name
    summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert len(a) == sum(len(s) for s in summary["sections"].values())
    for section, entries in summary["sections"].items():
        for name, s in entries.items():
            ours = a[f"{section}.{name}"]
            assert (math.isnan(ours.value) if s["value"] is None else ours.value == s["value"]), (section, name)
            assert ours.error == s["error"] and ours.unit == s["unit"] and ours.meaning == s["meaning"]
    assert a.texts == summary["texts"]
    for name, t in summary["tables"].items():
        table = a.tables[name]
        assert table.rows == t["rows"] and [(n, table.units[n]) for n in table] == [
            (c["name"], c["unit"]) for c in t["columns"]]
    assert a.cycle == kwargs.get("cycle", 3)


def test_the_scalars_and_tables_read_as_python(cli_run):
    a = gs.analyze(cli_run)
    k = a["modulus.K_peak"]
    assert k.unit == "Pa" and k.value > 0 and "Eq. (1)" in k.meaning
    assert a["modulus.alpha"].error is not None and a["modulus.alpha"].error > 0
    cycles = a.tables["hysteresis/cycles"]
    assert list(cycles["cycle"]) == [1.0, 2.0, 3.0] and cycles.units["loop_area"] == "J/m^3"
    assert cycles.frame().attrs["units"]["sigma_yy_peak"] == "Pa"
    df = a.frame()
    assert len(df) == len(a) and set(df.columns) == {"section", "name", "value", "error", "unit", "meaning"}


def test_bad_input_raises_the_analyzers_message(cli_run, tmp_path):
    for kwargs, flags in [({"cycle": 9}, ["--cycle", "9"]), ({"cycle": 0}, ["--cycle", "0"]),
                          ({"cycle": "first"}, ["--cycle", "first"]),
                          ({"fit_window": (0.5, 0.2)}, ["--fit-window", "0.5", "0.2"])]:
        code, _, message = cli(ANALYZE, cli_run, "--out", tmp_path / "x", "--no-figures", *flags, check=False)
        assert code == 2
        with pytest.raises(gs.BadInput) as e:
            gs.analyze(cli_run, **kwargs)
        assert str(e.value) == message
    missing = tmp_path / "missing"
    with pytest.raises(gs.BadInput) as e:
        gs.analyze(missing)
    assert str(e.value) == cli(ANALYZE, missing, "--no-figures", check=False)[2]
    # A damaged checkpoint: the reader's refusal, naming the file.
    damaged = tmp_path / "damaged"
    shutil.copytree(cli_run, damaged)
    file = damaged / "checkpoints" / "cycle-0002.h5"
    data = bytearray(file.read_bytes())
    data[len(data) // 2] ^= 0xFF
    file.write_bytes(bytes(data))
    code, _, message = cli(ANALYZE, damaged, "--no-figures", check=False)
    assert code == 2 and str(file) in message
    with pytest.raises(gs.CheckpointError) as e:
        gs.analyze(damaged)
    assert str(e.value) == message and e.value.file == str(file)
    with pytest.raises(gs.CheckpointError) as e:
        gs.open_run(damaged).checkpoint(2)
    assert str(e.value) == message
