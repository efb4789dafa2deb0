"""Experiment files: checked whole, with every file they name, before any arm runs."""

import os

from fgnp_evolver.config import ConfigError, read_yaml_mapping
from fgnp_evolver.experiment import load_experiment
import pytest

GOOD = """name: small
seeds: [0, 1]
held_out: {seed: 7, episodes: 3, steps: 60}
arms:
  gnp_fuzzy_rl: {kind: evolve, genome: genome.yaml}
  hand_written: {kind: rules}
"""


def write(tmp_path, text):
    path = tmp_path / 'experiment.yaml'
    path.write_text(text)
    return str(path)


def test_a_good_file_loads(tmp_path):
    assert list(load_experiment(write(tmp_path, GOOD))['arms']) == ['gnp_fuzzy_rl',
                                                                    'hand_written']


@pytest.mark.parametrize('change, words', [
    (('  hand_written: {kind: rules}\n', '  hand_written: {kind: rules}\n'
      '  hand_written: {kind: fuzzy_rl_only}\n'), 'given twice'),
    (('name: small\n', 'name: small\nname: other\n'), 'given twice'),
    (('seeds: [0, 1]', 'seeds: [0, 1, 0]'), 'seeds'),
    (('seeds: [0, 1]', 'seeds: [true]'), 'seeds'),
    (('  hand_written:', '  ../escape:'), 'arms'),
    (('  hand_written:', '  /tmp/x:'), 'arms'),
    (('genome: genome.yaml', 'genome: ../../../etc/passwd.yaml'), 'genome'),
    (('genome: genome.yaml', 'genome: nothing.yaml'), 'no shipped genome config'),
    (('held_out: {seed: 7, episodes: 3, steps: 60}', 'held_out: [1]'), 'held_out'),
    (('held_out: {seed: 7, episodes: 3, steps: 60}',
      'held_out: {seed: true, episodes: 3, steps: 60}'), 'held_out.seed'),
    (('held_out: {seed: 7, episodes: 3, steps: 60}',
      'held_out: {seed: 7, episodes: 1000000000, steps: 60}'), 'held_out.episodes'),
    (('name: small', 'name: ../up'), 'name'),
    (('arms:', 'evolve: {population: 1}\narms:'), 'population'),
    (('arms:', 'evolve: {cmaes: {sigma: .nan}}\narms:'), 'finite'),
    (('  hand_written: {kind: rules}', '  hand_written: {kind: rules, genome: genome.yaml}'),
     'takes no genome'),
])
def test_bad_files_get_one_line_naming_the_place(tmp_path, change, words):
    old, new = change
    assert old in GOOD
    with pytest.raises(ConfigError, match=words) as caught:
        load_experiment(write(tmp_path, GOOD.replace(old, new)))
    assert str(tmp_path) in str(caught.value) and '\n' not in str(caught.value)


def test_a_file_that_is_not_regular_or_too_large_is_refused(tmp_path):
    with pytest.raises(ConfigError):
        load_experiment(str(tmp_path))  # a directory
    big = tmp_path / 'big.yaml'
    big.write_text('name: x\n' + '#' * (2 * 1024 * 1024))
    with pytest.raises(ConfigError, match='big.yaml'):
        load_experiment(str(big))
    fifo = tmp_path / 'fifo.yaml'
    os.mkfifo(fifo)
    with pytest.raises(ConfigError, match='fifo.yaml'):
        read_yaml_mapping(str(fifo))


def test_the_shipped_experiments_load():
    from ament_index_python.packages import get_package_share_directory
    folder = os.path.join(get_package_share_directory('fgnp_evolver'), 'config', 'experiments')
    for name in ('paper.yaml', 'tiny.yaml'):
        load_experiment(os.path.join(folder, name))
