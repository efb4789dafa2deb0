"""Pictures carry content: trajectory extent, one shape per node, curves, GIF frames."""

import os

from fgnp_controller import genome as genomes
from fgnp_controller.episode import run_episode
from fgnp_controller.interpreter import Program
from fgnp_evolver import figures
from fgnp_evolver.fitness import FitnessConfig, score_episode
from fgnp_sim.world import World
import numpy as np
from PIL import Image
import pytest

EXAMPLE = os.path.join(os.path.dirname(__file__), '..', '..', 'fgnp_controller', 'examples',
                       'example_pursuit_avoid.json')


@pytest.fixture(scope='module')
def episode():
    states = run_episode(World(), Program(genomes.load(EXAMPLE)), 3, 3, 400)
    return states, score_episode(states, FitnessConfig(), 0.75, 0.65)


def saved(fig, path):
    fig.savefig(path, dpi=60)
    image = np.asarray(Image.open(path).convert('RGB'), dtype=float)
    assert image.shape[0] > 100 and image.shape[1] > 100
    assert image.std() > 10  # not a blank canvas
    return image


def test_trajectory_shows_the_recorded_path_to_scale(episode, tmp_path):
    states, score = episode
    fig = figures.trajectory_figure(states, score)
    ax = fig.axes[0]
    path = next(c for c in ax.collections if c.get_gid() == 'robot_path')
    drawn = path.get_offsets()
    assert len(drawn) == len(states)
    xs = [s.robot_x for s in states]
    ys = [s.robot_y for s in states]
    assert drawn[:, 0].min() == pytest.approx(min(xs)) and drawn[:, 0].max() == \
        pytest.approx(max(xs))
    assert drawn[:, 1].min() == pytest.approx(min(ys)) and drawn[:, 1].max() == \
        pytest.approx(max(ys))
    ball = next(c for c in ax.collections if c.get_gid() == 'ball_path').get_offsets()
    assert tuple(ball[-1]) == pytest.approx((states[-1].ball_x, states[-1].ball_y))
    assert ax.get_xlim()[0] < -0.75 and ax.get_xlim()[1] > 0.75  # the whole field
    text = ' '.join(t.get_text() for t in fig.texts)
    assert f'fitness {score.fitness:.1f}' in text and 'moving away penalty' in text
    saved(fig, tmp_path / 'trajectory.png')


def test_wall_contacts_are_marked(tmp_path):
    world = World()
    states = [world.reset(seed=0, robot=(0.6, 0.0, 0.0), ball=(-0.5, 0.5), max_steps=60)]
    states += [world.step(1.0, 0.0)[0] for _ in range(60)]
    score = score_episode(states, FitnessConfig(), 0.75, 0.65)
    fig = figures.trajectory_figure(states, score)
    marks = next(c for c in fig.axes[0].collections if c.get_gid() == 'contacts')
    assert len(marks.get_offsets()) == sum(s.wall_contact for s in states) > 0


def test_graph_drawing_has_one_shape_per_node(tmp_path):
    document = genomes.load(EXAMPLE)
    document['nodes'].append({'id': 20, 'type': 'speed', 'time': 2, 'next': 1})  # unreachable
    fig = figures.genome_figure(document, visits={7: 12, 1: 3})
    shapes = figures.node_shapes(fig)
    assert set(shapes) == {n['id'] for n in document['nodes']}
    assert type(shapes[2]).__name__ == 'RegularPolygon'  # the judgement node: a hexagon
    assert shapes[2].numvertices == 6
    assert type(shapes[0]).__name__ == 'Circle'
    assert type(shapes[7]).__name__ == 'FancyBboxPatch'
    grey = shapes[20].get_facecolor()
    assert grey[0] == grey[1] == grey[2] < 1.0  # unreachable: greyed
    labels = ' '.join(t.get_text() for t in fig.axes[0].texts)
    assert 'fuzzy_rl\nt=3' in labels and 'visits 12' in labels and 'N' in labels.split()
    saved(fig, tmp_path / 'graph.png')
    dot = figures.genome_dot(document, {7: 12})
    assert dot.count('shape=hexagon') == 1 and dot.count('shape=box') == 7
    assert dot.count('shape=circle') == 1 and 'visits 12' in dot and 'gray70' in dot
    assert dot.count(' -> ') == 4 + 1 + 1 + 4 + 1 + 1  # every connection, with branches


def test_visited_nodes_are_highlighted():
    document = genomes.load(EXAMPLE)
    shapes = figures.node_shapes(figures.genome_figure(document, visits={7: 5}))
    assert tuple(shapes[7].get_facecolor()) != tuple(shapes[1].get_facecolor())


def test_history_curves_of_several_runs(tmp_path):
    for name, offset in (('a', 0.0), ('b', 100.0)):
        (tmp_path / name).mkdir()
        rows = ['generation,best_fitness,mean_fitness,std_fitness,best_ever_fitness,'
                'evaluations,elapsed_s']
        rows += [f'{g},{offset + 10 * g},{offset + 5 * g},{2.0},{offset + 10 * g},{g},{g}'
                 for g in range(6)]
        (tmp_path / name / 'history.csv').write_text('\n'.join(rows) + '\n')
    fig = figures.history_figure([tmp_path / 'a' / 'history.csv', tmp_path / 'b' / 'history.csv'])
    lines = {line.get_gid(): line for line in fig.axes[0].lines}
    assert set(lines) == {'best_0', 'mean_0', 'best_1', 'mean_1'}
    assert list(lines['best_1'].get_ydata()) == [100 + 10 * g for g in range(6)]
    assert list(lines['mean_0'].get_xdata()) == list(range(1, 7))
    saved(fig, tmp_path / 'curves.png')


def test_arm_curves_average_the_seeds_of_each_arm(tmp_path):
    def history(name, offset):
        rows = ['generation,best_fitness,mean_fitness,std_fitness,best_ever_fitness,'
                'evaluations']
        rows += [f'{g},{offset + 10 * g},{offset + 5 * g},2.0,{offset + 10 * g},'
                 f'{1000 * (g + 1) + offset}' for g in range(4)]
        path = tmp_path / f'{name}.csv'
        path.write_text('\n'.join(rows) + '\n')
        return path
    fig = figures.arms_figure({'a': [history('a0', 0.0), history('a1', 100.0)],
                               'b': [history('b0', -50.0)]})
    best = {line.get_gid(): line for line in fig.axes[0].lines}
    mean = {line.get_gid(): line for line in fig.axes[1].lines}
    assert list(best['best_0'].get_ydata()) == [50 + 10 * g for g in range(4)]
    assert list(mean['mean_0'].get_ydata()) == [50 + 5 * g for g in range(4)]
    assert list(best['best_1'].get_ydata()) == [-50 + 10 * g for g in range(4)]
    # Against the episodes played (thousands), the seeds' mean: 1000 (g + 1) + the offset.
    assert list(best['best_0'].get_xdata()) == pytest.approx([1.05, 2.05, 3.05, 4.05])
    assert list(best['best_1'].get_xdata()) == pytest.approx([0.95, 1.95, 2.95, 3.95])
    saved(fig, tmp_path / 'arms.png')


def test_animation_writes_a_gif_with_the_frames(episode, tmp_path):
    states, _ = episode
    path = tmp_path / 'episode.gif'
    frames = figures.write_animation(states[:80], path, every=8)
    assert frames == 10
    with Image.open(path) as image:
        assert image.n_frames == 10


def test_contact_sheet_has_one_panel_per_episode(episode, tmp_path):
    states, score = episode
    fig = figures.contact_sheet([(states, score, f'elite {k}') for k in range(1, 6)])
    drawn = [ax for ax in fig.axes if ax.collections]
    assert len(drawn) == 5
    assert [ax.get_title().split('\n')[0] for ax in drawn] == [f'elite {k}' for k in
                                                               range(1, 6)]
    saved(fig, tmp_path / 'sheet.png')
