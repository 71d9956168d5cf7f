"""load_config and the errors: every bad input is a ConfigError (a ValueError)
naming the key or the file and what is allowed."""

import pytest

import pistonopt
from conftest import run_cli


def without_time(summary):
    return {key: value for key, value in summary.items() if key != "wall_time_s"}


def test_config_error_is_a_value_error():
    assert issubclass(pistonopt.ConfigError, ValueError)
    assert issubclass(pistonopt.NotConvergedError, RuntimeError)


def test_typed_access_by_dotted_key(base_config):
    cfg = pistonopt.load_config(base_config)
    assert cfg["groove.width_mm"] == 2.82
    assert cfg["numerics.grid"] == "custom"
    assert isinstance(cfg["numerics.axial_nodes"], int)
    cfg["groove.width_mm"] = 5.0
    assert cfg["groove.width_mm"] == 5.0
    assert cfg.given()["groove.width_mm"] == 5.0
    assert "groove.width_mm" in cfg and "groove.widht_mm" not in cfg


def test_keys_are_the_registry(base_config):
    cfg = pistonopt.load_config(base_config)
    listed = [line.split()[0] for line in run_cli("keys").stdout.splitlines() if "." in line.split(" ")[0]]
    assert cfg.keys() == listed


def test_a_changed_config_simulates_as_set(base_config):
    cfg = pistonopt.load_config(base_config, set={"numerics.grid": "thesis"})
    copy = cfg.copy()
    cfg["groove.width_mm"] = 4
    assert copy["groove.width_mm"] == 2.82
    by_config = pistonopt.simulate(cfg)
    by_set = pistonopt.simulate(base_config, set={"numerics.grid": "thesis", "groove.width_mm": 4.0})
    assert without_time(by_config.summary) == without_time(by_set.summary)


def test_a_bad_key_names_the_nearest(base_config):
    cfg = pistonopt.load_config(base_config)
    with pytest.raises(pistonopt.ConfigError, match=r"unknown key groove\.widht_mm \(did you mean groove\.width_mm\?\)") as caught:
        cfg["groove.widht_mm"] = 3.0
    assert caught.value.key == "groove.widht_mm"
    with pytest.raises(pistonopt.ConfigError, match="unknown key piston.clearence_um"):
        cfg["piston.clearence_um"]
    with pytest.raises(pistonopt.ConfigError, match=r"did you mean piston\.clearance_um"):
        pistonopt.simulate(base_config, set={"piston.clearence_um": 4})


def test_a_bad_value_names_the_key_and_what_is_allowed(base_config):
    with pytest.raises(pistonopt.ConfigError, match=r"groove\.width_mm = -1 is out of range: must be > 0") as caught:
        pistonopt.simulate(base_config, set={"groove.width_mm": -1.0})
    assert caught.value.key == "groove.width_mm"
    cfg = pistonopt.load_config(base_config)
    with pytest.raises(
        pistonopt.ConfigError,
        match=r"groove\.width_mm = 30 is out of range: groove\.edge_from_skirt_mm \+ groove\.width_mm = "
        r"37\.04 must be < piston\.length_mm = 16\.57",
    ):
        cfg["groove.width_mm"] = 30.0
    assert cfg["groove.width_mm"] == 2.82  # a rejected value changes nothing
    cfg.update({"groove.edge_from_skirt_mm": 4.0, "groove.width_mm": 8.0})
    assert (cfg["groove.edge_from_skirt_mm"], cfg["groove.width_mm"]) == (4.0, 8.0)


@pytest.mark.parametrize(
    "key, value, message",
    [
        ("numerics.axial_nodes", 5.5, "got float 5.5, expected integer"),
        ("groove.width_mm", "wide", 'got string "wide", expected float'),
        ("numerics.grid", "fine", 'numerics.grid = "fine" is not allowed: must be one of "custom", "thesis"'),
        ("groove.width_mm", [1.0], "expected a number, a string or a boolean"),
    ],
)
def test_a_wrong_type_or_choice_names_the_key(base_config, key, value, message):
    with pytest.raises(pistonopt.ConfigError, match=message) as caught:
        pistonopt.simulate(base_config, set={key: value})
    assert caught.value.key == key


def test_a_missing_file_names_it(tmp_path):
    missing = tmp_path / "missing.toml"
    with pytest.raises(pistonopt.ConfigError, match=f"no such file.*{missing.name}|{missing.name}.*no such file"):
        pistonopt.simulate(missing)
    with pytest.raises(pistonopt.ConfigError, match=missing.name):
        pistonopt.load_config(str(missing))
    with pytest.raises(pistonopt.ConfigError, match=missing.name):
        pistonopt.Problem(missing)


def test_a_malformed_file_names_the_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[piston]\ndiameter_mm = = 3\n")
    with pytest.raises(pistonopt.ConfigError, match=r"bad\.toml:2:.*TOML syntax error"):
        pistonopt.load_config(bad)


def test_numpy_values_and_a_set_that_is_no_dict(base_config):
    np = pytest.importorskip("numpy")
    cfg = pistonopt.load_config(
        base_config, set={"groove.width_mm": np.float64(4), "numerics.axial_nodes": np.int64(17)}
    )
    assert (cfg["groove.width_mm"], cfg["numerics.axial_nodes"]) == (4.0, 17)
    with pytest.raises(TypeError, match="expected a dict of dotted keys"):
        pistonopt.simulate(base_config, set=[("groove.width_mm", 4.0)])
