"""The study's distributions and defaults (study_config.py): the shipped file, overrides, refusals."""

from __future__ import annotations

import copy

import pytest
import yaml

from nao_coop_dynamics.study.study_config import STUDY_FILE, load_study_config, parse_study_config
from nao_coop_kinematics.model.config_io import config_dir
from nao_coop_kinematics.model.robot_config import ConfigError


@pytest.fixture(scope="module")
def data():
    return yaml.safe_load((config_dir() / STUDY_FILE).read_text())


def test_the_shipped_file_loads_as_the_paper_s_set_up(data):
    study = load_study_config()
    assert study == parse_study_config(data, str(config_dir() / STUDY_FILE))
    assert study.mass_range[0] <= study.mass_range[1] and study.side_range[0] <= study.side_range[1]
    assert study.samples >= 3 and study.t_final > 0 and list(study.bands) == sorted(study.bands)


def test_overrides_replace_only_what_is_given():
    study = load_study_config()
    changed = study.with_overrides(samples=30, t_final=None)
    assert changed.samples == 30 and changed.t_final == study.t_final and changed.bands == study.bands
    assert changed.with_overrides() == changed


def edited(data, path, value):
    changed = copy.deepcopy(data)
    *parents, key = path
    target = changed
    for parent in parents:
        target = target[parent]
    if value is KeyError:
        del target[key]
    else:
        target[key] = value
    return changed


@pytest.mark.parametrize(
    "path, value, fragment",
    [
        (("schema_version",), 2, "schema_version: unsupported"),
        (("object", "mass"), [0.5, 0.1], "object.mass: low 0.5 exceeds high 0.1"),
        (("object", "mass"), [0.1], r"object.mass: expected \[low, high\]"),
        (("object", "box_sides"), [0.0, 0.1], "object.box_sides: expected a positive number"),
        (("trajectory", "samples"), 2, "trajectory.samples: expected an integer >= 3"),
        (("trajectory", "samples"), True, "trajectory.samples: expected an integer >= 3"),
        (("trajectory", "t_final"), "long", "trajectory.t_final: expected a positive number"),
        (("trajectory", "branch_jump"), KeyError, "trajectory.branch_jump: missing key"),
        (("bands",), [0.2, 0.1], "bands: expected increasing numbers"),
        (("bands",), [0.1, 0.1], "bands: expected increasing numbers"),
        (("passive_friction", "viscous"), -1.0, "passive_friction.viscous: expected a number >= 0"),
        (("near_singular_sigma",), 0, "near_singular_sigma: expected a positive number"),
    ],
)
def test_a_bad_value_is_refused_naming_the_key(data, path, value, fragment):
    with pytest.raises(ConfigError, match=fragment) as error:
        parse_study_config(edited(data, path, value), "study.yaml")
    assert str(error.value).startswith("study.yaml: ")


def test_not_a_mapping():
    with pytest.raises(ConfigError, match="study.yaml: <top>: expected a mapping"):
        parse_study_config([1, 2], "study.yaml")
