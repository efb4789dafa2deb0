"""The sensitivity command on a tiny config: the tables, one row per variant and controller."""

import json
import os
import subprocess

import pytest


def shipped(name):
    from ament_index_python.packages import get_package_share_directory
    return os.path.join(get_package_share_directory('fgnp_evolver'), 'config', 'experiments',
                        name)


def sensitivity(config, out, cwd):
    return subprocess.run(['ros2', 'run', 'fgnp_evolver', 'sensitivity', '--config', str(config),
                           '--out', str(out), '--workers', '1'],
                          capture_output=True, text=True, cwd=cwd, timeout=600)


def test_a_tiny_run_writes_every_cell(tmp_path):
    result = sensitivity(shipped('sensitivity_tiny.yaml'), tmp_path / 'out', tmp_path)
    assert result.returncode == 0, result.stderr
    document = json.loads((tmp_path / 'out' / 'sensitivity.json').read_text())
    cells = {(row['variant'], row['controller']) for row in document['rows']}
    assert cells == {(v, c) for v in ('default', 'grip_30', 'no_exploration', 'pursuit_frozen',
                                      'frozen')
                     for c in ('example', 'fuzzy_rl_only', 'rules')}
    # The grip changes the physics: some controller scores differently in the two worlds.
    fitness = {(row['variant'], row['controller']): row['fitness'] for row in document['rows']}
    assert any(fitness[('default', c)] != fitness[('grip_30', c)]
               for c in ('example', 'fuzzy_rl_only', 'rules'))
    # A test-mode variant changes the GNP controllers' exploration, not the world: the rules
    # (which never explore) score the same, and some explorer scores differently.
    assert fitness[('default', 'rules')] == fitness[('no_exploration', 'rules')]
    assert any(fitness[('default', c)] != fitness[('no_exploration', c)]
               for c in ('example', 'fuzzy_rl_only'))
    # Their one learned type frozen, the GNP controllers play as with learning off.
    for controller in ('example', 'fuzzy_rl_only'):
        assert fitness[('pursuit_frozen', controller)] == fitness[('frozen', controller)]
    assert any(fitness[('default', c)] != fitness[('pursuit_frozen', c)]
               for c in ('example', 'fuzzy_rl_only'))
    table = (tmp_path / 'out' / 'sensitivity.md').read_text()
    assert '| grip_30 | max_acceleration = 30.0 |' in table
    assert '| no_exploration | the default world; test mode epsilon = 0.0 |' in table
    assert '| pursuit_frozen | the default world; test mode frozen_types = [fuzzy_rl] |' in table
    assert '## Fitness' in table and '## Wall-contact steps' in table
    # The same config gives the same files (no wall-clock time in them).
    again = sensitivity(shipped('sensitivity_tiny.yaml'), tmp_path / 'again', tmp_path)
    assert again.returncode == 0, again.stderr
    assert (tmp_path / 'again' / 'sensitivity.json').read_text() == \
        (tmp_path / 'out' / 'sensitivity.json').read_text()


@pytest.mark.parametrize('text, words', [
    ('name: x\nepisodes: {seed: 1, count: 0, steps: 10}\ncontrollers: {r: {kind: rules}}\n'
     'variants: {d: {}}\n', 'episodes.count'),
    ('name: x\nepisodes: {seed: 1, count: 1, steps: 10}\ncontrollers: {r: {kind: magic}}\n'
     'variants: {d: {}}\n', 'controllers.r.kind'),
    ('name: x\nepisodes: {seed: 1, count: 1, steps: 10}\ncontrollers: {r: {kind: rules}}\n'
     'variants: {d: {gravity: 3}}\n', "unknown setting 'gravity'"),
    ('name: x\nepisodes: {seed: 1, count: 1, steps: 10}\ncontrollers: {r: {kind: rules}}\n'
     'variants: {d: {max_acceleration: .nan}}\n', 'max_acceleration'),
    ('name: x\nepisodes: {seed: 1, count: 1, steps: 10}\ncontrollers: {r: {kind: rules}}\n'
     'variants: {d: {epsilon: 2}}\n', 'variants.d.epsilon must be a number in [0, 1]'),
    ('name: x\nepisodes: {seed: 1, count: 1, steps: 10}\ncontrollers: {r: {kind: rules}}\n'
     'variants: {d: {learn: maybe}}\n', 'variants.d.learn must be true or false'),
    ('name: x\nepisodes: {seed: 1, count: 1, steps: 10}\ncontrollers: {r: {kind: rules}}\n'
     'variants: {d: {online_learning: nowhere}}\n',
     'variants.d.online_learning must be one of everywhere, where_seen'),
    ('name: x\nepisodes: {seed: 1, count: 1, steps: 10}\ncontrollers: {r: {kind: rules}}\n'
     'variants: {d: {frozen_types: [ball_angle]}}\n',
     'variants.d.frozen_types must be a list of distinct learned node types'),
    ('name: x\nepisodes: {seed: 1, count: 1, steps: 10}\ncontrollers: {r: {kind: rules}}\n'
     'variants: {d: {frozen_types: hold_ball}}\n',
     'variants.d.frozen_types must be a list of distinct learned node types'),
    ('name: x\nepisodes: {seed: 1, count: 1, steps: 10}\ncontrollers: {r: {kind: rules}}\n'
     'variants: {d: {stop_at_goal: [fuzzy_rl]}}\n',
     'variants.d.stop_at_goal must be a list of distinct learned node types with a goal'),
    ('name: x\nepisodes: {seed: 1, count: 1, steps: 10, frozen_types: [hold_ball]}\n'
     'controllers: {r: {kind: rules}}\nvariants: {d: {}}\n',
     'episodes.frozen_types: a genome key, set in a variant'),
    ('name: x\nepisodes: {seed: 1, count: 1, steps: 10, online_learning: where_seen}\n'
     'controllers: {r: {kind: rules}}\nvariants: {d: {}}\n',
     'episodes.online_learning: a genome key, set in a variant'),
    ('name: x\nepisodes: {seed: 1, count: 1, steps: 10}\n'
     'controllers: {g: {kind: arm, arm: nope, results: nowhere}}\nvariants: {d: {}}\n',
     'no finished run'),
])
def test_bad_configs_get_one_line(tmp_path, text, words):
    config = tmp_path / 'bad.yaml'
    config.write_text(text)
    result = sensitivity(config, tmp_path / 'out', tmp_path)
    assert result.returncode == 2
    assert words in result.stderr and 'Traceback' not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_a_variant_sets_where_the_genomes_learn_online_and_only_for_itself():
    from fgnp_controller import genome as genomes
    from fgnp_evolver.sensitivity import _learning_where, _split_variant
    mode, world = _split_variant({'online_learning': 'where_seen', 'epsilon': 0.0,
                                  'max_acceleration': 30.0})
    assert mode == {'online_learning': 'where_seen', 'epsilon': 0.0}
    assert world == {'max_acceleration': 30.0}
    document = genomes.empty_genome()
    seen = _learning_where(document, 'where_seen')
    assert seen['online_learning'] == 'where_seen' and 'online_learning' not in document
    assert 'online_learning' not in _learning_where(seen, 'everywhere')  # the default


def test_a_variant_names_the_types_that_stop_at_their_goal_for_itself_alone():
    from fgnp_controller import genome as genomes
    from fgnp_evolver.sensitivity import _split_variant, _with_genome_keys
    mode, world = _split_variant({'stop_at_goal': ['approach_field'], 'friction': 0.5})
    assert mode == {'stop_at_goal': ['approach_field']} and world == {'friction': 0.5}
    document = genomes.empty_genome()
    stopping = _with_genome_keys(document, mode)
    assert stopping['stop_at_goal'] == ['approach_field'] and 'stop_at_goal' not in document
    assert 'stop_at_goal' not in _with_genome_keys(stopping, {'stop_at_goal': []})
    assert _with_genome_keys(stopping, {})['stop_at_goal'] == ['approach_field']


@pytest.mark.parametrize('name', ['sensitivity.yaml', 'exploration.yaml',
                                  'exploration_by_node.yaml', 'stop_at_goal.yaml',
                                  'long_test.yaml'])
def test_the_shipped_configs_resolve_against_the_committed_results(name):
    from fgnp_evolver.sensitivity import load_sensitivity, resolve_controllers
    repository = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    config = load_sensitivity(shipped(name))
    controllers = resolve_controllers(config, repository)
    assert set(controllers) == set(config['controllers'])
    # Every GNP controller is a genome read from a committed file (the rules are code).
    assert all(genome is not None for n, (genome, _) in controllers.items()
               if config['controllers'][n]['kind'] != 'rules')
