"""
Pictures of runs, episodes and individuals, with matplotlib (no ROS).

Each function returns a matplotlib Figure (the caller saves it), so tests can check what was
drawn: `trajectory_figure` (the paper's Fig. 4), `history_figure` (fitness curves),
`genome_figure` and `genome_dot` (the paper's Figs. 2 and 3), `contact_sheet`, and
`write_animation` (an animated GIF of an episode).
"""

import csv
import io
import math
import os

from fgnp_controller.jsonio import read_limited
from fgnp_controller.nodes import JudgementNode, node_class, START
from fgnp_sim.observation import WALL_NAMES
from fgnp_sim.parameters import WorldConfig
from fgnp_sim.world import STATE_INDEX
import matplotlib
matplotlib.use('Agg')
from matplotlib import patches  # noqa: E402,I100 (after the backend is chosen)
from matplotlib.animation import FuncAnimation, PillowWriter  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import networkx as nx  # noqa: E402
import numpy as np  # noqa: E402

# The simulator's default field (m): figures of episodes played on it.
HALF_LENGTH, HALF_WIDTH = 0.5 * WorldConfig.field_length, 0.5 * WorldConfig.field_width

_RX, _RY, _RT = STATE_INDEX['robot_x'], STATE_INDEX['robot_y'], STATE_INDEX['robot_theta']
_BX, _BY = STATE_INDEX['ball_x'], STATE_INDEX['ball_y']
_CONTACT = STATE_INDEX['wall_contact']
FIELD_COLOUR = '#1d6b2a'
UNREACHABLE_PER_COLUMN = 6  # nodes per column of a graph drawing's unreachable part


def draw_field(ax, half_length, half_width, wall=0.03):
    """Draw the field and its walls to scale (m) on an axes."""
    ax.add_patch(patches.Rectangle((-half_length - wall, -half_width - wall),
                                   2 * (half_length + wall), 2 * (half_width + wall),
                                   color='0.35', zorder=0))
    ax.add_patch(patches.Rectangle((-half_length, -half_width), 2 * half_length,
                                   2 * half_width, color=FIELD_COLOUR, zorder=1))
    ax.plot([0, 0], [-half_width, half_width], color='white', lw=0.8, alpha=0.5, zorder=2)
    ax.set_xlim(-half_length - 2 * wall, half_length + 2 * wall)
    ax.set_ylim(-half_width - 2 * wall, half_width + 2 * wall)
    ax.set_aspect('equal')
    ax.set_xlabel('x (m)')
    ax.set_ylabel('y (m)')


def draw_episode(ax, rows, half_length, half_width, robot_size=0.075):
    """Draw one episode: robot dots (spacing shows speed), ball path, start, end, contacts."""
    rows = np.asarray(rows, dtype=float)
    draw_field(ax, half_length, half_width)
    robot = ax.scatter(rows[:, _RX], rows[:, _RY], s=2.0, color='white', zorder=4,
                       label='robot path', gid='robot_path')
    ax.scatter(rows[:, _BX], rows[:, _BY], s=2.0, color='#ff6f3c', zorder=4,
               label='ball path', gid='ball_path')
    contacts = rows[rows[:, _CONTACT] > 0]
    if len(contacts):
        ax.scatter(contacts[:, _RX], contacts[:, _RY], s=30, marker='x', color='red',
                   zorder=6, label=f'wall contact ({len(contacts)} steps)', gid='contacts')
    ax.scatter(rows[0, _RX], rows[0, _RY], s=60, marker='o', facecolor='none',
               edgecolor='yellow', zorder=7, label='start')
    for row, edge in ((rows[0], 'yellow'), (rows[-1], 'red')):
        box = patches.Rectangle((row[_RX] - robot_size / 2, row[_RY] - robot_size / 2),
                                robot_size, robot_size, facecolor='#c0392b' if edge == 'red'
                                else 'none', edgecolor=edge, lw=1.2, zorder=8)
        box.set_transform(matplotlib.transforms.Affine2D().rotate_around(
            row[_RX], row[_RY], row[_RT]) + ax.transData)
        ax.add_patch(box)
    ax.scatter(rows[-1, _BX], rows[-1, _BY], s=50, color='#ff6f3c', edgecolor='black',
               zorder=8, label='ball at the end')
    return robot


def caption(score):
    """Return a caption: fitness and the Algorithm 1 breakdown."""
    terms = ', '.join(f'{k.replace("_", " ")} {v + 0.0:+.0f}'  # + 0.0: no "-0"
                      for k, v in score.breakdown.items())
    return (f'fitness {score.fitness:.1f} = {terms}\nwall contacts {score.wall_contacts}, '
            f'mean distance to the ball {score.mean_distance:.3f} m, '
            f'{100 * score.near_share:.0f} % of steps within 10 cm')


def trajectory_figure(rows, score, half_length=HALF_LENGTH, half_width=HALF_WIDTH, title=None):
    """Return the Fig. 4-style picture of one episode, with the fitness in the caption."""
    fig, ax = plt.subplots(figsize=(8, 7.6))
    draw_episode(ax, rows, half_length, half_width)
    ax.legend(loc='upper right', fontsize=7, framealpha=0.8)
    ax.set_title(title or f'episode {int(rows[0][0])}, {len(rows) - 1} steps')
    fig.text(0.5, 0.01, caption(score), ha='center', va='bottom', fontsize=7.5, wrap=True)
    fig.subplots_adjust(bottom=0.14)
    return fig


def contact_sheet(episodes, half_length=HALF_LENGTH, half_width=HALF_WIDTH, columns=5):
    """Return one figure of several episodes: [(rows, score, title), ...]."""
    count = len(episodes)
    columns = min(columns, count)
    lines = math.ceil(count / columns)
    fig, axes = plt.subplots(lines, columns, figsize=(3.6 * columns, 3.8 * lines),
                             squeeze=False)
    for ax in axes.flat[count:]:
        ax.axis('off')
    for ax, (rows, score, title) in zip(axes.flat, episodes):
        draw_episode(ax, rows, half_length, half_width)
        ax.set_title(f'{title}\nfitness {score.fitness:.0f}, contacts {score.wall_contacts}',
                     fontsize=9)
        ax.tick_params(labelsize=6)
        ax.set_xlabel('')
        ax.set_ylabel('')
    fig.tight_layout()
    return fig


def write_animation(rows, path, half_length=HALF_LENGTH, half_width=HALF_WIDTH, every=4,
                    fps=15, trail=120, robot_size=WorldConfig.robot_size):
    """Write an animated GIF of an episode, one frame every `every` steps."""
    rows = np.asarray(rows, dtype=float)
    fig, ax = plt.subplots(figsize=(5, 4.6))
    draw_field(ax, half_length, half_width)
    robot_trail = ax.scatter([], [], s=2, color='white', zorder=4)
    ball_trail = ax.scatter([], [], s=2, color='#ff6f3c', zorder=4)
    robot = patches.Rectangle((0, 0), robot_size, robot_size, facecolor='#c0392b',
                              edgecolor='yellow', zorder=8)
    ax.add_patch(robot)
    ball = patches.Circle((0, 0), 0.02135, color='#ff6f3c', zorder=8)
    ax.add_patch(ball)
    label = ax.text(-half_length, half_width + 0.035, '', fontsize=8, va='bottom')
    frames = range(0, len(rows), every)

    def draw(k):
        start = max(0, k - trail)
        robot_trail.set_offsets(rows[start:k + 1, [_RX, _RY]])
        ball_trail.set_offsets(rows[start:k + 1, [_BX, _BY]])
        x, y, theta = rows[k, _RX], rows[k, _RY], rows[k, _RT]
        robot.set_xy((x - robot_size / 2, y - robot_size / 2))
        robot.set_transform(matplotlib.transforms.Affine2D().rotate_around(x, y, theta) +
                            ax.transData)
        ball.center = (rows[k, _BX], rows[k, _BY])
        label.set_text(f'step {int(rows[k, 1])}')
        return robot_trail, ball_trail, robot, ball, label

    animation = FuncAnimation(fig, draw, frames=frames, blit=False)
    animation.save(path, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return len(frames)


def node_entries(node_ids):
    """Return {node id: times entered} of the node ids active step by step (not steps)."""
    entries = {}
    for k, node_id in enumerate(node_ids):
        if k == 0 or node_ids[k - 1] != node_id:
            entries[node_id] = entries.get(node_id, 0) + 1
    return entries


HISTORY_LIMIT = 64 * 1024 * 1024  # bytes: far above any run's history.csv


def read_history(path):
    """Return a history.csv as {column: numpy array}."""
    data = read_limited(path, HISTORY_LIMIT, ValueError)
    try:
        rows = list(csv.DictReader(io.StringIO(data.decode('utf-8'))))
    except (UnicodeDecodeError, csv.Error) as error:
        raise ValueError(f'{path}: not a history.csv: {error}') from None
    if not rows:
        raise ValueError(f'{path} has no generations')
    try:
        return {key: np.array([float(row[key]) for row in rows]) for key in rows[0]}
    except (TypeError, ValueError) as error:
        raise ValueError(f'{path}: not a history.csv of numbers: {error}') from None


def history_figure(paths, labels=None):
    """Return fitness curves of one or more runs: best, and mean with a std band."""
    fig, ax = plt.subplots(figsize=(8, 4.8))
    colours = plt.rcParams['axes.prop_cycle'].by_key()['color']
    for k, path in enumerate(paths):
        history = read_history(path)
        label = labels[k] if labels else os.path.basename(os.path.dirname(
            os.path.abspath(path))) or path
        colour = colours[k % len(colours)]
        generation = history['generation'] + 1
        ax.plot(generation, history['best_fitness'], color=colour, lw=1.8,
                label=f'{label}: best', gid=f'best_{k}')
        ax.plot(generation, history['mean_fitness'], color=colour, lw=1.0, ls='--',
                label=f'{label}: mean', gid=f'mean_{k}')
        ax.fill_between(generation, history['mean_fitness'] - history['std_fitness'],
                        history['mean_fitness'] + history['std_fitness'], color=colour,
                        alpha=0.12)
    _fitness_axes(ax)
    fig.tight_layout()
    return fig


def _fitness_axes(ax):
    ax.set_xlabel('generation')
    ax.set_ylabel('fitness (Algorithm 1)')
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)


def arms_figure(arms):
    """
    Return the fitness curves of several arms, each the mean over its seeds' runs.

    `arms` maps an arm's name to its runs' history.csv paths. Left: the generation's best,
    with a band from the lowest to the highest seed; right: the population's mean. Against
    the episodes played so far (the seeds' mean), so that arms of other population sizes
    and generation counts (arm (e)) compare at the same budget.
    """
    fig, (best_ax, mean_ax) = plt.subplots(1, 2, figsize=(11, 4.4), sharex=True)
    colours = plt.rcParams['axes.prop_cycle'].by_key()['color']
    for k, (name, paths) in enumerate(arms.items()):
        histories = [read_history(path) for path in paths]
        length = min(len(h['generation']) for h in histories)
        played = np.mean([h['evaluations'][:length] for h in histories], axis=0) / 1000.0
        best = np.array([h['best_fitness'][:length] for h in histories])
        mean = np.array([h['mean_fitness'][:length] for h in histories])
        colour = colours[k % len(colours)]
        label = f'{name} ({len(paths)} seeds)'
        best_ax.plot(played, best.mean(axis=0), color=colour, lw=1.8, label=label,
                     gid=f'best_{k}')
        best_ax.fill_between(played, best.min(axis=0), best.max(axis=0), color=colour,
                             alpha=0.15)
        mean_ax.plot(played, mean.mean(axis=0), color=colour, lw=1.8, label=label,
                     gid=f'mean_{k}')
    best_ax.set_title("generation's best (band: lowest to highest seed)", fontsize=10)
    mean_ax.set_title("population's mean", fontsize=10)
    for ax in (best_ax, mean_ax):
        _fitness_axes(ax)
        ax.set_xlabel('episodes played (thousands)')
    fig.tight_layout()
    return fig


# -- graphs of individuals ----------------------------------------------------------------------

def _branch_labels(genome, node):
    kind = node['type']
    if kind == 'nearest_wall':
        return list(WALL_NAMES)
    if kind in genome.get('judgement_sets', {}):
        return [s['name'] for s in genome['judgement_sets'][kind]]
    return [str(k) for k in range(len(node['branches']))]


def genome_graph(genome):
    """Return the genome as a networkx MultiDiGraph (node attributes: kind, label, reachable)."""
    graph = nx.MultiDiGraph()
    for node in genome['nodes']:
        kind = 'start' if node['type'] == START else (
            'judgement' if issubclass(node_class(node['type']), JudgementNode)
            else 'processing')
        label = node['type'] if kind != 'processing' else f"{node['type']}\nt={node['time']}"
        graph.add_node(node['id'], kind=kind, label=f"{node['id']}: {label}")
    for node in genome['nodes']:
        if 'branches' in node:
            for name, target in zip(_branch_labels(genome, node), node['branches']):
                graph.add_edge(node['id'], target, label=name)
        else:
            graph.add_edge(node['id'], node['next'], label='')
    start = next(n['id'] for n in genome['nodes'] if n['type'] == START)
    reachable = nx.descendants(graph, start) | {start}
    for node_id in graph.nodes:
        graph.nodes[node_id]['reachable'] = node_id in reachable
    return graph


def genome_dot(genome, visits=None):
    """Return the genome as Graphviz DOT text (hexagons judge, boxes process)."""
    graph = genome_graph(genome)
    lines = ['digraph genome {', '  rankdir=LR;', '  node [fontname="Helvetica"];']
    shapes = {'start': 'circle', 'judgement': 'hexagon', 'processing': 'box'}
    for node_id, data in graph.nodes(data=True):
        label = data['label'].replace('\n', '\\n')
        style = []
        if not data['reachable']:
            style.append('color=gray70, fontcolor=gray60')
        if visits and visits.get(node_id):
            label += f'\\nvisits {visits[node_id]}'
            style.append('style=filled, fillcolor="#ffcc80"')
        extra = (', ' + ', '.join(style)) if style else ''
        lines.append(f'  n{node_id} [shape={shapes[data["kind"]]}, label="{label}"{extra}];')
    for source, target, data in graph.edges(data=True):
        label = f' [label="{data["label"]}"]' if data['label'] else ''
        lines.append(f'  n{source} -> n{target}{label};')
    lines.append('}')
    return '\n'.join(lines) + '\n'


def _node_spacing(position, graph):
    """Return the smallest gap between columns, or twice the gap within one if less."""
    xs = sorted({round(float(x), 9) for x, _ in position.values()})
    gaps = [b - a for a, b in zip(xs, xs[1:])]
    by_layer = {}
    for node_id, data in graph.nodes(data=True):
        by_layer.setdefault(data['layer'], []).append(float(position[node_id][1]))
    for ys in by_layer.values():
        ys.sort()
        gaps += [2.0 * (b - a) for a, b in zip(ys, ys[1:])]
    return min(gaps + [1.0])


def genome_figure(genome, visits=None, title=None):
    """
    Return a drawing of a genome in the paper's style.

    Start node a circle, judgement nodes hexagons, processing nodes boxes labelled with type
    and execution time, edges labelled by branch, unreachable nodes greyed; with `visits`
    ({node id: count}, e.g. from a bag's active_node), the nodes that ran are highlighted.
    """
    graph = genome_graph(genome)
    start = next(n for n, d in graph.nodes(data=True) if d['kind'] == 'start')
    depth = nx.single_source_shortest_path_length(graph, start)
    last = max(depth.values()) + 1
    # Unreachable nodes go in columns of a few to the right, so that a genome with many of
    # them (most evolved ones) keeps its reachable part readable.
    unreachable = sorted(n for n in graph.nodes if n not in depth)
    for node_id, layer in depth.items():
        graph.nodes[node_id]['layer'] = layer
    for k, node_id in enumerate(unreachable):
        graph.nodes[node_id]['layer'] = last + k // UNREACHABLE_PER_COLUMN
    simple = nx.DiGraph(graph)
    position = nx.multipartite_layout(simple, subset_key='layer', scale=1.0)
    layers = max(d['layer'] for _, d in graph.nodes(data=True)) + 1
    fig, ax = plt.subplots(figsize=(max(8, 2.2 * layers), max(6, 0.5 * len(graph))))
    ax.set_aspect('equal')
    ax.axis('off')
    size = 0.42 * _node_spacing(position, graph)
    for source, target, data in graph.edges(data=True):
        (x0, y0), (x1, y1) = position[source], position[target]
        colour = '0.3' if graph.nodes[source]['reachable'] else '0.82'
        arrow = patches.FancyArrowPatch((x0, y0), (x1, y1), arrowstyle='-|>',
                                        mutation_scale=11, lw=0.7, color=colour,
                                        connectionstyle='arc3,rad=0.15', shrinkA=12,
                                        shrinkB=12, zorder=1)
        ax.add_patch(arrow)
        if data['label']:
            ax.text(0.6 * x0 + 0.4 * x1, 0.6 * y0 + 0.4 * y1, data['label'], fontsize=5,
                    color='0.25', ha='center', zorder=3)
    for node_id, data in graph.nodes(data=True):
        x, y = position[node_id]
        face = '#ffffff' if data['reachable'] else '#e6e6e6'
        edge = '#222222' if data['reachable'] else '#aaaaaa'
        count = (visits or {}).get(node_id, 0)
        if count:
            face = '#ffcc80'
        if data['kind'] == 'start':
            shape = patches.Circle((x, y), size * 0.6)
        elif data['kind'] == 'judgement':
            shape = patches.RegularPolygon((x, y), 6, radius=size * 0.75)
        else:
            shape = patches.FancyBboxPatch((x - size, y - size * 0.45), 2 * size, 0.9 * size,
                                           boxstyle='round,pad=0.01')
        shape.set(facecolor=face, edgecolor=edge, lw=1.0, zorder=2, gid=f'node_{node_id}')
        ax.add_patch(shape)
        text = data['label'] + (f'\nvisits {count}' if count else '')
        ax.text(x, y, text, fontsize=5.5, ha='center', va='center', zorder=4,
                color='black' if data['reachable'] else '#888888')
    xs = [p[0] for p in position.values()]
    ys = [p[1] for p in position.values()]
    ax.set_xlim(min(xs) - 3 * size, max(xs) + 3 * size)
    ax.set_ylim(min(ys) - 2 * size, max(ys) + 2 * size)
    reachable = sum(d['reachable'] for _, d in graph.nodes(data=True))
    ax.set_title(title or f'{len(graph)} nodes, {reachable} reachable from the start',
                 fontsize=10)
    fig.tight_layout()
    return fig


def node_shapes(fig):
    """Return the node shapes drawn by genome_figure ({node id: patch})."""
    shapes = {}
    for ax in fig.axes:
        for patch in ax.patches:
            gid = patch.get_gid()
            if gid and gid.startswith('node_'):
                shapes[int(gid[5:])] = patch
    return shapes
