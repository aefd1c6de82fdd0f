"""open_run reads a run directory through the checkpoint contract: the resolved configuration,
the journal's events, the cycles, and every checkpoint's tables as numpy arrays with their
units (docs/CHECKPOINT.md), the same numbers h5py reads; the units are the file's, else the C++
schema's (a version-1 file stores none)."""
import json

import h5py
import numpy as np
import pytest

import granular_solids as gs
from granular_solids import _core
from conftest import GOLDEN, SOURCE

GOLDEN_RUN = SOURCE / "tests" / "data" / "format-1" / "run"  # committed: 200 grains, cycles 0..2


@pytest.fixture(scope="module")
def run():
    return gs.open_run(GOLDEN_RUN)


@pytest.fixture(scope="module")
def fresh(tmp_path_factory):
    """A run of the current format: compaction and one cycle (a /peak)."""
    return gs.run(GOLDEN, tmp_path_factory.mktemp("fresh") / "run", max_cycles=1)


def test_the_run_holds_its_configuration_events_and_cycles(run):
    assert run.config == gs.Config.load(GOLDEN_RUN / "run.toml")
    assert run.config["packing.grains"] == 200 and run.config["packing.seed"] == 7
    lines = [json.loads(line) for line in open(GOLDEN_RUN / "journal.jsonl")]
    assert [e["event"] for e in run.events] == [e["event"] for e in lines]
    for ours, theirs in zip(run.events, lines):  # the same fields and values; JSON's null is NaN
        assert list(ours) == list(theirs)
        for key, value in theirs.items():
            assert np.isnan(ours[key]) if value is None else ours[key] == value, (theirs["event"], key)
    assert run.cycles == [0, 1, 2] and not run.finished


def test_every_column_is_the_files_and_carries_its_unit(run):
    for cycle in run.cycles:
        c = run.checkpoint(cycle)
        assert c.cycle == cycle
        with h5py.File(c.file, "r") as f:
            assert c.digest == f.attrs["state_digest"] and c.step == f.attrs["step"]
            for table in [c.grains, c.contacts, c.samples] + ([c.peak.grains, c.peak.contacts, c.peak.wall_contacts]
                                                               if c.peak else []):
                assert sorted(table) == sorted(k for k in f[table.name] if isinstance(f[table.name][k], h5py.Dataset))
                for name, column in table.items():
                    stored = f[table.name][name][()]
                    assert column.dtype == stored.dtype and np.array_equal(column, stored), (table.name, name)
                    assert table.units[name] is not None, (table.name, name)  # every documented column
            for name, value in c.walls.items():
                assert value == f["state/walls"].attrs[name] and c.walls.units[name] in ("m", "m/s", "N/m")


def test_units_are_those_of_docs_checkpoint(run):
    c = run.checkpoint(2)
    assert c.grains.units["x"] == "m" and c.grains.units["vx"] == "m/s" and c.grains.units["mass"] == "kg/m"
    assert c.grains.units["inertia"] == "kg m" and c.grains.units["torque"] == "N" and c.grains.units["id"] == "1"
    assert c.contacts.units["normal_force"] == "N/m" and c.samples.units["sigma_yy"] == "Pa"
    assert c.samples.units["kinetic_energy"] == "J/m" and c.peak.contacts.units["branch_x"] == "m"
    assert c.peak.attributes.units["sigma_yy"] == "Pa" and c.attributes.units["time"] == "s"
    assert c.contacts.units["i"] == "1" and c.attributes.units["step"] == "1" and c.attributes.units["config"] == "-"
    assert gs.units.unit_of("state/grains", "x", stored="km") == "km"  # a file's own unit wins
    assert gs.units.unit_of("state/grains", "a_diagnostic") is None


def test_the_units_table_is_the_cpp_schemas():
    assert gs.units.CHECKPOINT_UNITS == _core.checkpoint_units()
    assert "N/m" not in (SOURCE / "python" / "granular_solids" / "units.py").read_text()  # no copy of it
    table = gs.units.CHECKPOINT_UNITS
    assert list(table["state/grains"])[:4] == ["id", "x", "y", "vx"] and table[""]["time"] == "s"
    assert table["state/protocol"]["cycle_loop_area"] == "J/m^3" and table["samples"]["step"] == "1"


def test_every_unit_of_a_fresh_checkpoint_is_the_files(fresh):
    for cycle in fresh.cycles:
        c = fresh.checkpoint(cycle)
        assert c.peak is not None or cycle == 0
        with h5py.File(c.file, "r") as f:
            assert f.attrs["format_version"] == _core.checkpoint_format_version >= 2
            for path in [""] + c.groups():
                g = c.group(path) if path else None
                h = f[path] if path else f
                datasets = [k for k in h if isinstance(h[k], h5py.Dataset)] if path else []
                assert sorted(g or []) == sorted(datasets), path
                for name in datasets:
                    stored = h[name].attrs["units"]
                    # The table alone gives what the file says too: the file was labelled from it.
                    assert g.units[name] == stored == gs.units.unit_of(path, name), (path, name)
                attributes = g.attributes if path else c.attributes
                companions = [n for n in h.attrs if n.endswith("_units") and n[:-len("_units")] in h.attrs]
                assert sorted(attributes) == sorted(set(h.attrs) - set(companions)), path
                for name in attributes:
                    stored = h.attrs.get(name + "_units")
                    expected = stored if stored is not None else gs.units.CHECKPOINT_UNITS[path][name]
                    assert attributes.units[name] == expected == gs.units.unit_of(path, name), (path, name)


def test_a_version_1_checkpoint_has_the_units_of_a_fresh_one(run, fresh):
    old, new = run.checkpoint(1), fresh.checkpoint(1)
    assert old.groups() == new.groups()
    for path in old.groups():
        assert old.group(path).units == new.group(path).units, path
        assert old.group(path).attributes.units == new.group(path).attributes.units, path
    assert old.attributes.units == new.attributes.units


def test_a_checkpoints_config_peak_and_frames(run):
    c = run.checkpoint()  # the last
    assert c.cycle == 2 and c.config == run.config
    assert c.peak.cycle == 2 and c.peak.sigma_yy == c.peak.attributes["sigma_yy"] > 0
    assert run.checkpoint(0).peak is None
    assert c.grains.rows == 200 and c.contacts.rows == len(c.contacts["i"])
    df = c.grains.frame()
    assert list(df.columns)[:3] == ["id", "x", "y"] and df.attrs["units"]["x"] == "m" and len(df) == 200
    cycles = run.events_frame("cycle_completed")
    assert list(cycles["cycle"]) == [1, 2] and list(cycles["digest"]) == [run.checkpoint(k).digest for k in (1, 2)]
    assert c.group("/state/protocol").attributes["phase"] in ("loading", "finished")


def test_asking_for_what_is_not_there_raises_with_the_names(run, tmp_path):
    with pytest.raises(gs.BadInput, match=r"cycle 7: no checkpoint .*cycle-0007.h5 \(the run has cycles 0..2\)"):
        run.checkpoint(7)
    with pytest.raises(gs.UsageError, match=r"run.toml: cannot read \(is this a run directory\?\)"):
        gs.open_run(tmp_path / "nothing")


def test_the_frames_of_a_cycle_as_tables_with_their_units(tmp_path):
    """A run with output.frames_per_branch = 3: its cycle's six frames, each the file's datasets
    (read here with h5py as a user would) as Tables, loading then unloading."""
    cfg = gs.Config.load(GOLDEN)
    cfg["output.frames_per_branch"] = 3
    run = gs.run(cfg, tmp_path / "run", max_cycles=1)
    frames = run.frames(1)
    assert len(frames) == 6 and frames.cycle == 1 and frames.frames_per_branch == 3
    assert [f.phase for f in frames] == ["loading"] * 3 + ["unloading"] * 3
    eps = list(frames.index["eps_yy"])
    assert eps == [f.eps_yy for f in frames] and frames.index.units["eps_yy"] == "1"
    assert eps[0] < eps[1] < eps[2] and eps[3] > eps[4] > eps[5]
    assert eps[2] == run.checkpoint(1).peak.attributes["eps_yy"]  # the branch's end is a frame
    with h5py.File(frames.file, "r") as f:
        g = f["frames/0004"]
        f4 = frames[4]
        assert f4.frame == 4 and f4.attributes["step"] == g.attrs["step"]
        assert (f4.grains["x"] == g["grains/position"][:, 0]).all() and (f4.grains["fy"] == g["grains/force"][:, 1]).all()
        assert (f4.contacts["normal_force"] == g["contacts/normal_force"][()]).all()
    assert f4.grains.units["x"] == "m" and f4.grains.units["vx"] == "m/s" and f4.grains.units["fx"] == "N/m"
    assert f4.contacts.units["overlap"] == "m" and f4.attributes.units["time"] == "s"
    assert f4.grains.rows == 200 and f4.contacts.rows > 0 and len(f4.grains.frame()) == 200
    with pytest.raises(gs.BadInput, match=r"cycle 2: no frames .*cycle-0002.h5"):
        run.frames(2)
    with pytest.raises(gs.BadInput, match=r"cycle 0: expected a cycle number >= 1"):
        run.frames(0)
