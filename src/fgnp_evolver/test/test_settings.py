"""Typed settings: read once from the config, every default from the schema."""

from fgnp_evolver.config import config_hash, ConfigError, load_config, SCHEMA
from fgnp_evolver.evolution import pick_episodes, validation_episodes
from fgnp_evolver.fitness import FitnessConfig
from fgnp_evolver.settings import RunSettings
import pytest

MINIMAL = {'seed': 4, 'generations': 2, 'population': 3, 'episodes': 1, 'steps': 10}
# Sections whose defaults are another type's: Algorithm 1's and the simulator's.
OWN_TYPES = ('fitness', 'world')


def schema_leaves(node=SCHEMA, path=()):
    """Yield (path, schema) of every setting that is a value, not a section."""
    for key, child in node.get('properties', {}).items():
        if key in OWN_TYPES and not path:
            continue
        if child.get('type') == 'object' and 'properties' in child:
            yield from schema_leaves(child, path + (key,))
        else:
            yield path + (key,), child


def setting(settings, path):
    """Return the value of a config path in the settings (test.learn is test.mode.learn)."""
    if path[:1] == ('test',) and path[1] in ('learn', 'epsilon'):
        path = ('test', 'mode', path[1])
    value = settings
    for key in path:
        value = getattr(value, key)
    return value


def config_value(config, path):
    for key in path:
        if not isinstance(config, dict) or key not in config:
            return None
        config = config[key]
    return config


def test_every_optional_setting_has_a_schema_default_and_the_settings_hold_it():
    settings = RunSettings.from_config(dict(MINIMAL, validation={}))
    optional = [(path, node) for path, node in schema_leaves()
                if path[-1] not in SCHEMA['required'] or len(path) > 1]
    assert len(optional) >= 25
    for path, node in optional:
        assert 'default' in node, f'{".".join(path)} has no default in the schema'
        value = setting(settings, path)
        if isinstance(node['default'], list):
            value = list(value)
        assert value == node['default'], '.'.join(path)
    assert settings.fitness == FitnessConfig() and settings.world == {}


def test_a_value_the_config_gives_is_the_setting():
    config = load_config()
    settings = RunSettings.from_config(config)
    given = 0
    for path, _ in schema_leaves():
        value = config_value(config, path)
        if value is not None:
            found = setting(settings, path)
            assert (list(found) if isinstance(value, list) else found) == value, path
            given += 1
    assert given >= 20
    assert settings.fitness == FitnessConfig(**config['fitness'])


def test_defaults_are_not_written_into_the_config_or_its_hash():
    settings = RunSettings.from_config(dict(MINIMAL))
    assert settings.config == MINIMAL
    assert settings.config_hash == config_hash(MINIMAL)


def test_a_config_without_validation_has_none_and_one_with_it_has_its_episodes():
    bare = RunSettings.from_config(dict(MINIMAL))
    assert bare.validation is None
    assert validation_episodes(bare) == [] and pick_episodes(bare) == []
    settings = RunSettings.from_config(dict(MINIMAL, validation={'episodes': 3,
                                                                 'pick_episodes': 4}))
    assert settings.validation.top == SCHEMA['properties']['validation']['properties'][
        'top']['default']
    assert len(validation_episodes(settings)) == 3 and len(pick_episodes(settings)) == 4


def test_hill_climbing_is_due_every_few_generations_and_on_stagnation():
    climbing = RunSettings.from_config(dict(MINIMAL, hill_climbing={
        'top': 2, 'every': 3, 'stagnation': 4, 'budget': 5})).hill_climbing
    assert [g for g in range(9) if climbing.due(g, 0)] == [2, 5, 8]
    assert climbing.due(0, 4) and not climbing.due(0, 3)
    assert not RunSettings.from_config(dict(MINIMAL)).hill_climbing.due(2, 10)


def test_changed_settings_are_checked_again_and_keep_the_rest():
    settings = RunSettings.from_config(dict(MINIMAL, workers=1))
    longer = settings.changed({'generations': 9})
    assert longer.generations == 9 and longer.workers == 1 and settings.generations == 2
    with pytest.raises(ConfigError, match='population'):
        settings.changed({'population': 1})
    with pytest.raises(ConfigError, match='the resumed config: seed'):
        settings.changed({'seed': -1}, 'the resumed config')


def test_the_settings_cannot_be_changed_in_place():
    settings = RunSettings.from_config(dict(MINIMAL))
    with pytest.raises(AttributeError):
        settings.generations = 5
    with pytest.raises(AttributeError):
        settings.ros.stall_timeout = 1.0
