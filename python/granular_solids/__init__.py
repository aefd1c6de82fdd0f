"""granular_solids: the simulator and analyzer of 2D granular solids under cyclic uniaxial load,
from Python (docs/PYTHON.md).

The package binds the project's own libraries (pybind11, module ``_core``) and re-implements
none of them: ``Config`` is the parameter table of ``granular-sim check`` with its messages,
``run`` and ``resume`` are the runner of ``granular-sim run`` and ``resume``, ``open_run`` reads
run directories through the checkpoint contract (numpy arrays, each with its unit),
``analyze`` is the analysis of ``granular-analyze``. Errors are exceptions carrying the
command line's messages. pandas, where present, gives DataFrames (``.frame()``).

    import granular_solids as gs
    cfg = gs.Config({"packing.grains": 200, "packing.width": 25.0, "packing.height": 60.0})
    run = gs.run(cfg, "runs/demo", max_cycles=3)
    a = gs.analyze(run)
    print(a["modulus.K_peak"])          # Scalar(value=..., error=..., unit='Pa', meaning=...)
"""
import json
import math
import numbers
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import NamedTuple, Optional

from . import _core
from ._core import (BadInput, CheckpointError, ConfigError, Error, PackingError, Progress, RunBusy,
                    UsageError)
from ._core import names
from .units import CHECKPOINT_UNITS, unit_of

__all__ = ["Config", "run", "resume", "open_run", "analyze", "Run", "Checkpoint", "Table", "Quantities",
           "Peak", "Frames", "Frame", "Analysis", "Scalar", "Progress", "Error", "ConfigError", "PackingError", "UsageError",
           "RunBusy", "BadInput", "CheckpointError", "RunFailed", "producer", "parameters"]

producer = _core.producer  # "granular-solids 0.1.0": the program that writes the checkpoints
__version__ = producer.split()[-1]


class RunFailed(Error):
    """The run failed (exit code 1 of granular-sim): the message is the journal's ``run_failed``
    reason; the last good checkpoint is kept and the run resumes from it."""

    def __init__(self, message, step=None, reason=None):
        super().__init__(message)
        self.step, self.reason = step, reason


def _pandas():
    try:
        import pandas
    except ImportError as e:
        raise ImportError("granular_solids: DataFrames need pandas (Debian: apt-get install python3-pandas)") from e
    return pandas


# ---- The configuration ------------------------------------------------------------------------

def _toml_value(key, value):
    """A Python value as TOML text, for the C++ reader (which gives the messages)."""
    if isinstance(value, bool) or getattr(getattr(value, "dtype", None), "kind", "") == "b":  # numpy's too
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))  # '0.3', '1e-07', 'inf', 'nan': all TOML floats
    if isinstance(value, os.PathLike):
        value = os.fspath(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False).replace("\x7f", "\\u007f")  # a TOML basic string
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(key, v) for v in value) + "]"
    raise TypeError(f"Config: key '{key}' = {value!r}: expected a number, a string or a boolean")


def _python_value(text):
    try:
        import tomllib
        return tomllib.loads("v = " + text)["v"]
    except ImportError:  # Python < 3.11: the values the table writes are JSON too, but for inf and nan
        return {"inf": math.inf, "+inf": math.inf, "-inf": -math.inf, "nan": math.nan}.get(text) or json.loads(text)


class Parameter(NamedTuple):
    """One row of the parameter table (docs/CONFIG.md)."""
    key: str
    type: str
    unit: str
    default: str  # as written in run.toml
    range: str
    meaning: str


def parameters():
    """Every key with its type, unit, default, range and meaning, in the order of docs/CONFIG.md."""
    return [Parameter(*row) for row in _core.parameter_table()]


class Config(Mapping):
    """A run's configuration: every key of docs/CONFIG.md by its dotted name, with its default.

    ``cfg["packing.grains"] = 200`` checks the key and the value as ``granular-sim`` reads a file
    (type, range; an unknown key names the nearest one) and raises ConfigError with the same
    message, "Config" standing for the file name; ``validate()`` adds the checks across keys,
    which ``run`` makes too. ``Config(mapping)`` sets keys in turn; ``Config.load(path)`` and
    ``Config.from_toml(text)`` read TOML exactly as the command line does.
    """

    _WHERE = "Config"

    def __init__(self, values=None):
        self._c = _core.Config()
        for key, value in (values or {}).items():
            self[key] = value

    @classmethod
    def _wrap(cls, c):
        cfg = cls.__new__(cls)
        cfg._c = c
        return cfg

    @classmethod
    def load(cls, path):
        """A TOML file, checked as ``granular-sim check`` checks it."""
        return cls._wrap(_core.Config.load(os.fspath(path)))

    @classmethod
    def from_toml(cls, text, name="<toml>"):
        """TOML text; ``name`` stands for the file name in messages."""
        return cls._wrap(_core.Config.parse(text, name))

    def __getitem__(self, key):
        try:
            return _python_value(self._c.get(key, self._WHERE))
        except ConfigError as e:
            raise KeyError(str(e)) from None

    def __setitem__(self, key, value):
        self._c.set(key, _toml_value(key, value), self._WHERE)

    def __iter__(self):
        return (row[0] for row in _core.parameter_table())

    def __len__(self):
        return len(_core.parameter_table())

    def __contains__(self, key):
        return any(row[0] == key for row in _core.parameter_table())

    def __eq__(self, other):
        return isinstance(other, Config) and self._c == other._c

    def unit(self, key):
        """The unit of ``key`` ("m", "Pa", "1", "Rav", "-")."""
        for p in parameters():
            if p.key == key:
                return p.unit
        raise KeyError(key)

    def validate(self):
        """The checks across keys (grains fit the box, periodic width, time step, ...); returns self."""
        self._c.check(self._WHERE)
        return self

    def copy(self):
        return Config._wrap(self._c.copy())

    def to_toml(self):
        """The resolved configuration as RUN/run.toml holds it."""
        return self._c.to_toml()

    def to_dict(self):
        return {key: self[key] for key in self}

    def changed(self):
        """The keys whose value differs from the default."""
        defaults = Config()
        return {key: self[key] for key in self if _core.Config.get(self._c, key, "") != defaults._c.get(key, "")}

    def __repr__(self):
        return f"Config({self.changed()!r})"


def _as_config(config):
    if config is None:
        return Config()
    if isinstance(config, Config):
        return config
    if isinstance(config, (str, os.PathLike)):
        return Config.load(config)
    if isinstance(config, Mapping):
        return Config(config)
    raise TypeError(f"config: expected a Config, a TOML file or a mapping of keys, got {type(config).__name__}")


# ---- Tables of arrays with units --------------------------------------------------------------

class _WithUnits(Mapping):
    """Named values, each with its unit (``units``), by item or attribute: ``m["x"]``, ``m.x``."""

    def __init__(self, items, units):
        self._items, self.units = dict(items), dict(units)

    def __getitem__(self, name):
        return self._items[name]

    def __iter__(self):
        return iter(self._items)

    def __len__(self):
        return len(self._items)

    def __getattr__(self, name):
        try:
            return self.__dict__["_items"][name]
        except KeyError:
            raise AttributeError(name) from None


class Quantities(_WithUnits):
    """Named scalars (a group's attributes) with their units: ``q["width"]``, ``q.units["width"]``."""

    def __repr__(self):
        return "Quantities(" + ", ".join(f"{k}={v!r} [{self.units.get(k)}]" for k, v in self._items.items()
                                         if not (isinstance(v, str) and len(v) > 40)) + ")"


class Table(_WithUnits):
    """Equal-length columns as numpy arrays, each with its unit: ``t["x"]`` (or ``t.x``),
    ``t.units["x"]``; ``t.attributes`` holds the group's scalars; ``t.frame()`` is a pandas
    DataFrame with the units in ``df.attrs["units"]``."""

    def __init__(self, name, columns, units, attributes=None, description=""):
        super().__init__(columns, units)
        self.name, self.description = name, description
        self.attributes = attributes if attributes is not None else Quantities({}, {})

    @property
    def rows(self):
        return len(next(iter(self._items.values()))) if self._items else 0

    def frame(self):
        df = _pandas().DataFrame(self._items)
        df.attrs["units"] = dict(self.units)
        return df

    def __repr__(self):
        cols = ", ".join(f"{n} [{self.units.get(n)}]" for n in self._items)
        return f"Table('{self.name}', {self.rows} rows: {cols})"


_NO_GROUP = {"columns": {}, "attributes": {}, "units": {}}


def _checkpoint_table(groups, path):
    g = groups.get(path, _NO_GROUP)
    # The documented columns first, in the order of docs/CHECKPOINT.md, then the others by name.
    known = list(CHECKPOINT_UNITS.get(path, {}))
    columns = sorted(g["columns"], key=lambda n: (known.index(n), "") if n in known else (len(known), n))
    return Table(path, {n: g["columns"][n] for n in columns},
                 {n: unit_of(path, n, g["units"].get(n)) for n in columns}, _group_quantities(groups, path))


def _group_quantities(groups, path):
    g = groups.get(path, _NO_GROUP)
    return _quantities(path, g["attributes"], g["units"])


def _quantities(path, attrs, stored):
    # A NAME_units companion is the unit of NAME, which .units gives: not a quantity of its own.
    suffix = _core.units_suffix
    kept = [n for n in attrs if not (n.endswith(suffix) and n[:-len(suffix)] in attrs)]
    return Quantities({n: attrs[n] for n in kept}, {n: unit_of(path, n, stored.get(n)) for n in kept})


class Peak:
    """The configuration at the cycle's maximum compression (/peak): ``grains``, ``contacts``,
    ``wall_contacts`` (Tables) and the attributes (``peak.sigma_yy``, ``peak.attributes.units``)."""

    def __init__(self, groups):
        self.attributes = _group_quantities(groups, names.peak.kGroup)
        self.grains = _checkpoint_table(groups, names.peak.grains.kGroup)
        self.contacts = _checkpoint_table(groups, names.peak.contacts.kGroup)
        self.wall_contacts = _checkpoint_table(groups, names.peak.wall_contacts.kGroup)

    def __getattr__(self, name):  # peak.sigma_yy: an attribute of /peak
        if "attributes" not in self.__dict__:
            raise AttributeError(name)
        return getattr(self.attributes, name)

    def __repr__(self):
        return (f"Peak(cycle={self.attributes.get(names.peak.cycle)}, "
                f"sigma_yy={self.attributes.get(names.peak.sigma_yy)} Pa, "
                f"{self.grains.rows} grains, {self.contacts.rows} contacts)")


class Checkpoint:
    """One verified checkpoint (docs/CHECKPOINT.md), read by the same reader as the simulator:
    ``grains``, ``contacts`` (``/state``), ``walls`` (Quantities), ``samples`` (this cycle's
    stress-strain series), ``peak`` (None for cycle 0), ``protocol``; ``attributes`` are the
    root's (``cycle``, ``step``, ``time`` [s], ``state_digest``, ...); ``group(path)`` any group."""

    def __init__(self, file):
        self.file = Path(file)
        data = _core.read_checkpoint(self.file)
        self._groups = data["groups"]
        root = names.root
        self.attributes = _quantities(root.kGroup, data["root"], data["root_units"])
        self.cycle, self.step, self.time = (self.attributes.get(root.cycle), self.attributes.get(root.step),
                                            self.attributes.get(root.time))
        self.digest = self.attributes.get(root.state_digest)
        self.grains = _checkpoint_table(self._groups, names.state.grains.kGroup)
        self.contacts = _checkpoint_table(self._groups, names.state.contacts.kGroup)
        self.walls = _group_quantities(self._groups, names.state.walls.kGroup)
        self.protocol = _checkpoint_table(self._groups, names.state.protocol.kGroup)
        self.samples = _checkpoint_table(self._groups, names.samples.kGroup)
        self.peak = Peak(self._groups) if names.peak.kGroup in self._groups else None

    @property
    def config(self):
        """The resolved configuration the run used (root attribute ``config``)."""
        return Config.from_toml(self.attributes[names.root.config], f"{self.file}:/{names.root.config}")

    def groups(self):
        return sorted(self._groups)

    def group(self, path):
        path = path.strip("/")
        if path not in self._groups:
            raise KeyError(f"{self.file}: group /{path}: missing")
        return _checkpoint_table(self._groups, path)

    def __repr__(self):
        return f"Checkpoint('{self.file}', cycle={self.cycle}, step={self.step}, {self.grains.rows} grains)"


# ---- Run directories --------------------------------------------------------------------------

class Run:
    """A run directory (docs/CHECKPOINT.md): ``config`` (RUN/run.toml), ``events`` (the journal),
    ``cycles`` (the cycles with a checkpoint), ``checkpoint(n)``. Read as it is on disk at each
    access, so a Run opened during a run sees it grow."""

    def __init__(self, path):
        self.path = Path(path)
        toml_file = self.path / _core.run_config_file
        try:
            text = toml_file.read_text()
        except OSError:
            raise UsageError(f"{toml_file}: cannot read (is this a run directory?)") from None
        self.config = Config.from_toml(text, str(toml_file))

    @property
    def events(self):
        """The journal's events, as dicts in order ({"seq", "event", "wall_time", fields...})."""
        file = self.path / _core.journal_file
        if not file.exists():
            return []
        return _core.read_journal(file)[0]

    def events_frame(self, event=None):
        """The events (of one type, e.g. "cycle_completed") as a pandas DataFrame."""
        rows = [e for e in self.events if event is None or e["event"] == event]
        return _pandas().DataFrame(rows)

    @property
    def cycles(self):
        """The cycles with a checkpoint, ascending (0: after compaction)."""
        return [cycle for cycle, _ in _core.list_checkpoints(self.path)]

    @property
    def finished(self):
        """Whether the journal records the run's end (limit cycle or loading.max_cycles)."""
        return any(e["event"] == "run_finished" for e in self.events)

    def checkpoint(self, cycle="last"):
        """Checkpoint of ``cycle`` (a number, or "last")."""
        listed = _core.list_checkpoints(self.path)
        if not listed:
            raise BadInput(f"run directory {self.path}: not a run: no checkpoints/cycle-NNNN.h5")
        if cycle == "last":
            return Checkpoint(listed[-1][1])
        if isinstance(cycle, bool) or not isinstance(cycle, numbers.Integral) or cycle < 0:
            raise BadInput(f"cycle {cycle!r}: expected a cycle number or 'last'")
        for c, file in listed:
            if c == cycle:
                return Checkpoint(file)
        raise BadInput(f"cycle {cycle}: no checkpoint {_core.checkpoint_path(self.path, int(cycle))} "
                       f"(the run has cycles {listed[0][0]}..{listed[-1][0]})")

    def frames(self, cycle):
        """The states written inside ``cycle`` (output.frames_per_branch > 0): a Frames."""
        if isinstance(cycle, bool) or not isinstance(cycle, numbers.Integral) or cycle < 1:
            raise BadInput(f"cycle {cycle!r}: expected a cycle number >= 1 (the compaction has no frames)")
        file = Path(_core.frames_path(self.path, int(cycle)))
        if not file.exists():
            raise BadInput(f"cycle {cycle}: no frames {file} (frames are written with output.frames_per_branch > 0; "
                           f"this run has {_core.run_config_file} output.frames_per_branch = "
                           f"{self.config['output.frames_per_branch']})")
        return Frames(file)

    def resume(self, **options):
        """``resume(self.path, ...)``."""
        return resume(self.path, **options)

    def __repr__(self):
        return f"Run('{self.path}', cycles {self.cycles})"


# ---- Frames inside a cycle ---------------------------------------------------------------------

class Frame:
    """One state inside a cycle (docs/CHECKPOINT.md, "Frames inside a cycle"): ``attributes``
    (frame, step, time [s], eps_yy, sigma_xx, sigma_yy, sigma_xy [Pa], phase), ``grains`` (id,
    radius, omega, x, y, vx, vy, fx, fy: the file's G x 3 vectors as columns) and ``contacts``
    (i, j, normal_force, tangential_force, overlap), Tables with their units."""

    def __init__(self, group):
        attrs = {n: _h5_value(v) for n, v in group.attrs.items() if not n.endswith(_core.units_suffix)}
        self.attributes = Quantities(attrs, {n: _h5_value(group.attrs.get(n + _core.units_suffix, "")) or None
                                             for n in attrs})
        for name in ("frame", "step", "time", "eps_yy", "phase"):
            setattr(self, name, attrs.get(name))
        grains, contacts = group["grains"], group["contacts"]
        columns, units = {}, {}
        for name in ("id", "radius", "omega"):
            columns[name], units[name] = grains[name][()], _h5_units(grains[name])
        for name, parts in (("position", ("x", "y")), ("velocity", ("vx", "vy")), ("force", ("fx", "fy"))):
            data, unit = grains[name][()], _h5_units(grains[name])
            for k, part in enumerate(parts):
                columns[part], units[part] = data[:, k].copy(), unit
        self.grains = Table(group.name + "/grains", columns, units)
        self.contacts = _h5_table(contacts, list(contacts))

    def __repr__(self):
        return (f"Frame({self.frame}, {self.phase}, eps_yy={self.eps_yy:.6g}, {self.grains.rows} grains, "
                f"{self.contacts.rows} contacts)")


def _h5_value(v):
    """An HDF5 attribute as Python: bytes as str, numpy scalars as int or float."""
    if isinstance(v, bytes):
        return v.decode()
    return v.item() if hasattr(v, "item") else v


def _h5_units(dataset):
    return _h5_value(dataset.attrs.get("units", ""))


def _h5_table(group, columns):
    """The datasets `columns` of an h5py group as a Table with their units."""
    return Table(group.name, {n: group[n][()] for n in columns}, {n: _h5_units(group[n]) for n in columns})


class Frames(Sequence):
    """The frames of one cycle (RUN/frames/cycle-NNNN.h5, read with h5py): ``frames[f]`` is
    frame f (a Frame, 0 .. 2N-1: N on loading, N on unloading), ``index`` a Table of every
    frame's step, time, strain and stress, ``cycle`` and ``frames_per_branch`` from the file."""

    def __init__(self, file):
        import h5py  # Debian's python3-h5py (scripts/setup)
        self.file = Path(file)
        with h5py.File(self.file, "r") as f:
            if _h5_value(f.attrs.get("format", "")) != _core.frames_format:
                raise BadInput(f"{self.file}: not a granular-solids frames file (attribute format)")
            self.cycle = _h5_value(f.attrs["cycle"])
            self.frames_per_branch = _h5_value(f.attrs["frames_per_branch"])
            index = f["index"]
            order = ["frame", "step", "time", "eps_yy", "sigma_xx", "sigma_yy", "sigma_xy", "phase"]
            columns = sorted(index, key=lambda n: (order.index(n), "") if n in order else (len(order), n))
            self.index = _h5_table(index, columns)
            self._frames = [Frame(f["frames"][name]) for name in sorted(f["frames"], key=int)]

    def __getitem__(self, k):
        return self._frames[k]

    def __len__(self):
        return len(self._frames)

    def __repr__(self):
        return f"Frames('{self.file}', cycle {self.cycle}, {len(self)} frames)"


def open_run(path):
    """The run directory ``path`` (a Run)."""
    return Run(path)


def _finish(rc, run_dir):
    if rc == 1:
        failed = [e for e in Run(run_dir).events if e["event"] == "run_failed"]
        step, reason = (failed[-1].get("step"), failed[-1].get("reason")) if failed else (None, "see stderr")
        raise RunFailed(f"run failed at step {step}: {reason}\n  the last good checkpoint is kept in "
                        f"{Path(run_dir) / 'checkpoints'}", step, reason)
    return Run(run_dir)


def run(config=None, out=None, threads=1, max_cycles=None, progress=None, echo=False):
    """A new run into the directory ``out``, by the runner of ``granular-sim run``.

    config: a Config, a TOML file, a mapping of keys, or None (the defaults: the paper's packing).
    threads: threads of the step loop (the results are bit-identical for any count).
    max_cycles: stop after this cycle as if interrupted (``granular-sim run --max-cycles``).
    progress: called at every sample with a Progress (phase, cycle, step, eps_yy, sigma_yy
        [Pa], fraction); an exception it raises stops the run cleanly and is raised again.
    echo: print the command line's lines (per cycle) on standard output.
    Ctrl-C stops the run at the next sample, cleanly: the checkpoint being written is finished,
    the journal says where it stopped, and KeyboardInterrupt is raised; ``resume(out)``
    continues it. Returns the Run; raises ConfigError, PackingError, UsageError (``out`` holds a
    run already), RunBusy or RunFailed with the command line's messages.
    """
    if out is None:
        raise UsageError("run: give out, the run directory to create")
    cfg = _as_config(config).validate()
    rc = _core.run_new(cfg._c, os.fspath(out), threads, max_cycles, progress, echo)
    return _finish(rc, out)


def resume(path, threads=1, max_cycles=None, progress=None, echo=False):
    """Continue the run ``path`` from its newest valid checkpoint (``granular-sim resume``), to
    the end its run.toml sets or to ``max_cycles``; the same options and errors as ``run``. A
    finished run is left as it is. Returns the Run."""
    rc = _core.resume_run(os.fspath(path), threads, max_cycles, progress, echo)
    return _finish(rc, path)


# ---- The analysis -----------------------------------------------------------------------------

class Scalar(NamedTuple):
    """One scalar of the analysis: value, standard error (None where not applicable), unit and
    meaning; summary.json's null value is NaN here."""
    value: float
    error: Optional[float]
    unit: str
    meaning: str


class Analysis(Mapping):
    """The analyzer's analysis of one run at one cycle (docs/ANALYSIS.md): every scalar of
    summary.json by "section.name" (``a["modulus.K_peak"]``, a Scalar), ``sections``
    ({section: {name: Scalar}}), ``texts`` and ``tables`` ({name: Table}, e.g.
    "hysteresis/cycles", "modulus/curves"); ``frame()`` lists the scalars."""

    def __init__(self, run_dir, data):
        self.run = Path(run_dir)
        self.sections = {
            section: {name: Scalar(v, e if e >= 0 and math.isfinite(e) else None, u, m)
                      for name, (v, e, u, m) in entries.items()}
            for section, entries in data["scalars"].items()}
        self.texts = data["texts"]
        self.tables = {name: Table(name, columns, dict(zip(names, units)), description=description)
                       for name, (description, columns, names, units) in data["tables"].items()}

    def __getitem__(self, key):
        section, _, name = key.partition(".")
        try:
            return self.sections[section][name]
        except KeyError:
            raise KeyError(f"{key}: no such scalar (sections: {', '.join(self.sections)})") from None

    def __iter__(self):
        return (f"{s}.{n}" for s, entries in self.sections.items() for n in entries)

    def __len__(self):
        return sum(len(entries) for entries in self.sections.values())

    def frame(self):
        """The scalars as a DataFrame: section, name, value, error, unit, meaning."""
        return _pandas().DataFrame([(s, n, *v) for s, entries in self.sections.items() for n, v in entries.items()],
                                   columns=["section", "name", "value", "error", "unit", "meaning"])

    @property
    def cycle(self):
        """The analysed cycle."""
        return int(self["run.analysed_cycle"].value)

    def __repr__(self):
        return f"Analysis('{self.run}', cycle {self.cycle}, {len(self)} scalars, {len(self.tables)} tables)"


def analyze(run, cycle="last", tolerance=None, fit_window=(0.1, 1.0), peak_window=0.05, out=None):
    """The analysis of ``granular-analyze RUN`` (the analyzer's library) at ``cycle`` (a number or
    "last"), with its options (``--tolerance``, ``--fit-window``, ``--peak-window``). With ``out``,
    also writes summary.json, the CSV tables and results.h5 there, as ``granular-analyze RUN --out
    OUT --no-figures`` does. Raises BadInput or CheckpointError with the analyzer's messages."""
    run_dir = run.path if isinstance(run, Run) else Path(run)
    lo, hi = (float(x) for x in fit_window)
    if not (lo >= 0 and hi > lo):
        raise BadInput(f"--fit-window {lo:g} {hi:g}: expected 0 <= LO < HI")
    if not (1e-6 <= peak_window <= 1.0):
        raise BadInput(f"--peak-window {peak_window:g}: expected a fraction in [1e-06, 1]")
    if tolerance is not None and not tolerance > 0:
        raise BadInput(f"--tolerance {tolerance:g}: expected a positive number")
    data = _core.analyze(run_dir, str(cycle), tolerance, lo, hi, float(peak_window),
                         None if out is None else Path(out))
    return Analysis(run_dir, data)
