"""The plot command on a real run and a real bag, as a user runs it."""

import subprocess

import numpy as np
from PIL import Image
import pytest


def run(*args, cwd, timeout=300):
    return subprocess.run(list(args), capture_output=True, text=True, cwd=cwd, timeout=timeout)


@pytest.fixture(scope='module')
def evolved(tmp_path_factory):
    where = tmp_path_factory.mktemp('evolved')
    result = run('ros2', 'run', 'fgnp_evolver', 'evolve', '--no-ros', '--generations', '2',
                 '--restarts', '1', '--population', '8', '--steps', '150',
                 '--out', str(where / 'run'),
                 '--record-best', str(where / 'best_bag'), cwd=where)
    assert result.returncode == 0, result.stderr
    return where


def picture(path):
    image = np.asarray(Image.open(path).convert('RGB'), dtype=float)
    assert image.std() > 10
    return image


def test_every_picture_from_the_run_and_its_bag(evolved):
    where = evolved
    commands = [
        ['trajectory', 'best_bag', '-o', 'fig4.png', '--episode', '1'],
        ['animation', 'best_bag', '-o', 'episode.gif', '--every', '10'],
        ['graph', 'run/best.json', '--bag', 'best_bag', '--dot', 'graph.dot', '-o',
         'graph.png'],
        ['history', 'run/history.csv', '-o', 'curves.png'],
        ['contact-sheet', 'run', '-o', 'sheet.png'],
    ]
    for command in commands:
        result = run('ros2', 'run', 'fgnp_evolver', 'plot', *command, cwd=where)
        assert result.returncode == 0, (command, result.stderr)
    for name in ('fig4.png', 'graph.png', 'curves.png', 'sheet.png'):
        picture(where / name)
    with Image.open(where / 'episode.gif') as gif:
        assert gif.n_frames == 16  # 151 states, one frame every 10 steps
    dot = (where / 'graph.dot').read_text()
    assert dot.startswith('digraph genome') and 'visits' in dot


def test_a_bag_is_drawn_on_the_field_it_was_recorded_on(evolved):
    # A bag holds states, not the field: on a larger field the walls are drawn elsewhere.
    for name, size in (('default.png', []), ('large.png', ['--field-length', '2.2',
                                                           '--field-width', '1.8'])):
        result = run('ros2', 'run', 'fgnp_evolver', 'plot', 'trajectory', 'best_bag', '-o',
                     name, *size, cwd=evolved)
        assert result.returncode == 0, result.stderr
    default, large = picture(evolved / 'default.png'), picture(evolved / 'large.png')
    assert default.shape != large.shape or np.abs(default - large).mean() > 1.0


@pytest.mark.parametrize('command, words', [
    (['trajectory', 'no_such_bag', '-o', 'x.png'], 'no_such_bag'),
    (['trajectory', 'best_bag', '-o', 'x.png', '--episode', '99'], 'no episode 99'),
    (['graph', 'run/history.csv', '-o', 'x.png'], 'not valid JSON'),
    (['trajectory', 'best_bag', '-o', 'x.png', '--field-length', '-1'], '--field-length'),
    (['animation', 'best_bag', '-o', 'x.gif', '--field-width', 'nan'], '--field-width'),
])
def test_bad_input_gets_one_line(evolved, command, words):
    result = run('ros2', 'run', 'fgnp_evolver', 'plot', *command, cwd=evolved)
    assert result.returncode == 2
    assert words in result.stderr and 'Traceback' not in result.stderr
