"""The settings table: the single source of defaults, units and ranges."""

from dataclasses import fields
import os

from fgnp_sim.parameters import SETTINGS, WORLD_SETTINGS, WorldConfig
import pytest
import yaml


def test_world_config_defaults_are_the_table_defaults():
    config = WorldConfig()
    assert [f.name for f in fields(config)] == [s.name for s in WORLD_SETTINGS]
    for setting in WORLD_SETTINGS:
        assert getattr(config, setting.name) == setting.default


def test_shipped_yaml_names_every_setting_with_its_default():
    path = os.path.join(os.path.dirname(__file__), '..', 'config', 'sim.yaml')
    with open(path) as stream:
        values = yaml.safe_load(stream)['/**']['ros__parameters']
    assert set(values) == set(SETTINGS)
    for name, value in values.items():
        assert value == pytest.approx(SETTINGS[name].default), name


@pytest.mark.parametrize('name, value, words', [
    ('control_period', 0.0, 'control_period must be in'),
    ('control_period', float('nan'), 'control_period must be in'),
    ('substeps', 2.5, 'whole number'),
    ('ball_mode', 'rolling', 'one of passive, kicked'),
    ('corner_triangles', 1, 'true or false'),
    ('robot_mass', 'heavy', 'must be a number'),
])
def test_bad_values_are_refused_with_the_reason(name, value, words):
    assert words in SETTINGS[name].check(value)
    if name in WorldConfig.__dataclass_fields__:
        with pytest.raises(ValueError, match=words):
            WorldConfig(**{name: value})


def test_good_values_pass():
    assert SETTINGS['mode'].check('lockstep') is None
    assert SETTINGS['substeps'].check(8) is None
    assert SETTINGS['control_period'].check(0.01) is None
