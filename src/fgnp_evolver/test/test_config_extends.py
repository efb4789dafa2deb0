"""A config that extends another: its parent's values, its own over them."""

import shutil

from fgnp_evolver import config as config_module
from fgnp_evolver.config import ConfigError, load_config, merge, shipped_config_path
import pytest


def shipped(name):
    return load_config(shipped_config_path(name))


def test_an_arm_config_is_its_parent_and_its_one_difference():
    core = shipped('evolve_learned_core.yaml')
    assert shipped('evolve_learned_one_step.yaml') == merge(core, {'genome': {
        'time_range': [1, 1]}})
    assert shipped('evolve_learned_low_mutation.yaml') == merge(core, {
        'mutation_probability': 0.03})
    assert shipped('evolve_learned_repeat.yaml') == merge(
        shipped('evolve_learned_one_step.yaml'), {'genome': {'idle': 'repeat',
                                                             'idle_wait': None}})
    assert shipped('evolve_learned_restarts_repeat.yaml') == merge(
        shipped('evolve_learned_restarts.yaml'), {'genome': {'idle': 'repeat',
                                                             'idle_wait': None}})
    assert shipped('evolve_learned_wait_repeat.yaml') == merge(
        shipped('evolve_learned_restarts.yaml'), {'genome': {'idle_after_wait': 'repeat'}})
    assert shipped('evolve_orbit_restarts.yaml') == merge(shipped('evolve.yaml'),
                                                          {'restarts': {'runs': 4}})
    assert shipped('evolve_learned_validated_test.yaml') == merge(
        shipped('evolve_learned_wait_repeat.yaml'), {'validation': {'mode': 'test'}})
    assert shipped('evolve_learned_narrow.yaml') == merge(
        shipped('evolve_learned_wait_repeat.yaml'), {
            'genome': {'behaviour_models': {'hold_ball': 'hold_ball_narrow'}},
            'restarts': {'runs': 8}})
    assert shipped('evolve_learned_stop_at_goal.yaml') == merge(
        shipped('evolve_learned_narrow.yaml'), {'genome': {'stop_at_goal': ['approach_field']}})
    # Arm (n) keeps arm (l)'s ranking and waits but has a node set of its own.
    wait = shipped('evolve_learned_wait.yaml')
    assert core['selection'] == wait['selection'] and core['validation'] == wait['validation']
    assert core['genome']['idle_wait'] == 30 and core['genome']['idle'] == 'stop'
    assert 'ball_angle' in wait['genome']['instances']
    assert set(core['genome']['instances']) == {
        'ball_distance', 'wall_distance', 'approach_field', 'hold_ball', 'escape_wall',
        'fuzzy_rl'}


def test_a_config_of_ones_own_can_extend_a_shipped_one(tmp_path):
    path = tmp_path / 'mine.yaml'
    path.write_text('extends: evolve_learned_core.yaml\npopulation: 20\n'
                    'genome: {instances: {hold_ball: 3, ball_distance: 2}}\n')
    mine = load_config(str(path))
    core = shipped('evolve_learned_core.yaml')
    assert mine['population'] == 20 and core['population'] != 20
    assert mine['genome']['instances'] == {'hold_ball': 3, 'ball_distance': 2}
    assert mine['genome']['judgement_sets'] == core['genome']['judgement_sets']
    assert mine['selection'] == core['selection']


@pytest.mark.parametrize('parent, words', [
    ('5', 'file name'), ("''", 'file name'), ('[evolve.yaml]', 'file name'),
    ('../config/evolve.yaml', 'file name'), ('/etc/passwd', 'file name'),
    ('"evolve\\0.yaml"', 'file name'), ('..yaml', 'file name'),
    ('nothing.yaml', 'no shipped evolve config'),
])
def test_an_extends_that_names_no_shipped_config_is_refused(tmp_path, parent, words):
    path = tmp_path / 'mine.yaml'
    path.write_text(f'extends: {parent}\npopulation: 20\n')
    with pytest.raises(ConfigError, match=words) as caught:
        load_config(str(path))
    assert str(path) in str(caught.value) and 'extends' in str(caught.value)


def test_a_cycle_of_extends_is_refused(tmp_path, monkeypatch):
    shutil.copy(config_module.default_config_path(), tmp_path / 'evolve.yaml')
    monkeypatch.setattr(config_module, 'default_config_path',
                        lambda: str(tmp_path / 'evolve.yaml'))
    (tmp_path / 'a.yaml').write_text('extends: b.yaml\npopulation: 20\n')
    (tmp_path / 'b.yaml').write_text('extends: a.yaml\npopulation: 30\n')
    with pytest.raises(ConfigError, match='cycle'):
        load_config(str(tmp_path / 'a.yaml'))
    (tmp_path / 'b.yaml').write_text('extends: evolve.yaml\npopulation: 30\n')
    assert load_config(str(tmp_path / 'a.yaml'))['population'] == 20
    for broken in ('[1, 2]\n', 'population: [\n'):  # not a mapping; not YAML
        (tmp_path / 'b.yaml').write_text(broken)
        with pytest.raises(ConfigError, match=r'a\.yaml: extends: .*b\.yaml'):
            load_config(str(tmp_path / 'a.yaml'))


def test_the_evolve_command_runs_the_main_job_unless_told_otherwise(tmp_path):
    from fgnp_evolver.commands.evolve import parser, resolve
    from fgnp_evolver.settings import RunSettings

    runs = iter(range(10))

    def settings(*args):
        out = str(tmp_path / f'run_{next(runs)}')
        return resolve(parser().parse_args([*args, '--out', out]))[0]

    default = settings()
    assert default == RunSettings.from_config(shipped('evolve_learned_stop_at_goal.yaml'))
    # GNP of pre-trained Fuzzy-RL behaviours: learned node types, no hand-written behaviour.
    types = set(default.genome.instances)
    assert {'approach_field', 'hold_ball', 'escape_wall', 'fuzzy_rl'} <= types
    assert not types & {'orbit', 'avoid_north', 'speed'}
    assert default.restarts.runs == 8
    once = settings('--restarts', '1')
    assert once.restarts.runs == 1 and once.genome == default.genome
    assert settings('--config', config_module.default_config_path()) == \
        RunSettings.from_config(shipped('evolve.yaml'))
