"""Config is the parameter table of granular-sim: the same defaults, the same resolved TOML, and
the same messages for the same bad input (with "Config" where the command line names the file)."""
import json
import math
import tomllib

import pytest

import granular_solids as gs
from conftest import SIM, cli


def toml_file(file, values):
    """KEY = VALUE lines (TOML dotted keys) of a mapping of dotted keys."""
    file.write_text("".join(f"{k} = {json.dumps(v) if isinstance(v, (str, bool)) else repr(v)}\n" for k, v in values.items()))
    return file


def test_defaults_are_the_tables_and_resolve_as_granular_sim_check_does(tmp_path):
    cfg = gs.Config()
    for p in gs.parameters():
        value = cfg[p.key]
        assert value == tomllib.loads("v = " + p.default)["v"], p.key
        assert type(value) is {"integer": int, "real": float, "string": str, "boolean": bool}[p.type], p.key
    empty = tmp_path / "empty.toml"
    empty.write_text("")
    assert cfg.to_toml() == cli(SIM, "check", empty)[1]
    assert len(cfg) == len(gs.parameters()) and "packing.grains" in cfg and "packing.grain" not in cfg
    assert cfg.unit("packing.width") == "Rav" and cfg.unit("contact.normal_stiffness") == "Pa"


def test_keys_set_from_python_resolve_as_the_same_keys_in_a_file(tmp_path):
    values = {"packing.grains": 300, "packing.polydispersity": 0.3, "packing.seed": 12, "contact.friction": 0.5,
              "damping.mode": "coefficient", "loading.max_cycles": 5, "loading.inertial_number": 2e-3,
              "time.step": 1e-7, "contact.normal_stiffness": 1e11, "output.checkpoint_vtk": False}
    cfg = gs.Config(values)
    file = toml_file(tmp_path / "c.toml", values)
    assert cfg.to_toml() == cli(SIM, "check", file)[1]
    assert gs.Config.load(file) == cfg
    assert gs.Config.from_toml(cfg.to_toml()) == cfg
    assert cfg.changed() == values
    assert cfg.copy() == cfg and cfg.copy() is not cfg


BAD = [
    ("packing.grains", 0, "0"),                      # out of range
    ("packing.grains", 2.5, "2.5"),                  # a real for an integer
    ("packing.polydispersity", 1.0, "1.0"),          # the open end of [0, 1)
    ("packing.mean_radius", math.inf, "inf"),        # not finite
    ("packing.grain", 3, "3"),                       # unknown key, with the nearest
    ("neighbour.skin", 0.2, "0.2"),                  # unknown section's key
    ("damping.mode", "restitutio", '"restitutio"'),  # not one of the names, with the nearest
    ("loading.rate_control", 3, "3"),                # an integer for a string
    ("contact.law", True, "true"),                   # a boolean for a string
    ("output.checkpoint_vtk", 0, "0"),               # an integer for a boolean
    ("output.checkpoint_vtk", "false", '"false"'),   # a string for a boolean
]


@pytest.mark.parametrize("key,value,toml", BAD, ids=[b[0] + "=" + b[2] for b in BAD])
def test_a_bad_key_or_value_raises_the_command_lines_message(tmp_path, key, value, toml):
    section, field = key.split(".")
    file = tmp_path / "bad.toml"
    file.write_text(f"[{section}]\n{field} = {toml}\n")
    code, _, message = cli(SIM, "check", file, check=False)
    assert code == 2 and message.startswith(f"{file}: ")
    with pytest.raises(gs.ConfigError) as loaded:
        gs.Config.load(file)
    assert str(loaded.value) == message
    with pytest.raises(gs.ConfigError) as assigned:
        gs.Config()[key] = value
    assert str(assigned.value) == message.replace(str(file), "Config", 1)


@pytest.mark.parametrize("keys", [{"packing.grains": 5000}, {"loading.min_cycles": 8, "loading.max_cycles": 4},
                                  {"packing.width": 5.0}, {"time.step": 1e-5}])
def test_checks_across_keys_come_with_validate_and_the_same_message(tmp_path, keys):
    file = toml_file(tmp_path / "cross.toml", keys)
    code, _, message = cli(SIM, "check", file, check=False)
    assert code == 2
    cfg = gs.Config(keys)  # each key is valid alone
    with pytest.raises(gs.ConfigError) as e:
        cfg.validate()
    assert str(e.value) == message.replace(str(file), "Config", 1)


def test_a_toml_syntax_error_and_a_missing_file_raise_the_command_lines_message(tmp_path):
    file = tmp_path / "syntax.toml"
    file.write_text("[packing\ngrains = 3\n")
    message = cli(SIM, "check", file, check=False)[2]
    with pytest.raises(gs.ConfigError) as e:
        gs.Config.from_toml(file.read_text(), str(file))
    assert str(e.value) == message and "TOML syntax error" in message
    missing = tmp_path / "missing.toml"
    with pytest.raises(gs.ConfigError) as e:
        gs.Config.load(missing)
    assert str(e.value) == cli(SIM, "check", missing, check=False)[2]


def test_reading_an_unknown_key_is_a_key_error_naming_the_nearest():
    with pytest.raises(KeyError, match="did you mean 'packing.grains'"):
        gs.Config()["packing.grain"]
    with pytest.raises(TypeError):
        gs.Config()["packing.grains"] = None
