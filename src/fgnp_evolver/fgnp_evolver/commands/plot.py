"""
`ros2 run fgnp_evolver plot`: pictures of episodes, runs and individuals.

    plot trajectory BAG -o fig.png [--episode N]      the paper's Fig. 4, fitness in the caption
    plot animation BAG -o episode.gif [--episode N]   the same episode, animated
    plot history RUN/history.csv [...] -o curves.png  best, and mean with a std band, per run
    plot graph GENOME -o graph.png [--dot graph.dot] [--bag BAG]   the individual's graph;
                                                       with a bag, the nodes that ran
    plot contact-sheet RUN -o sheet.png               the top 5 elites on a held-out episode
"""

import argparse
from collections import Counter
import os
import sys

from fgnp_controller import genome as genomes
from fgnp_controller.jsonio import write_text_atomic
from fgnp_sim.bag import read_episodes
from fgnp_sim.parameters import WorldConfig

from ..config import load_config
from ..evaluation import episodes_for, play_episodes, TEST_STREAM
from ..fitness import FitnessConfig, score_episode
from ..settings import RunSettings


def _episode(bag, episode):
    episodes = read_episodes(bag)
    if not episodes:
        raise ValueError(f'{bag} has no world_state messages')
    number = episode if episode is not None else min(episodes)
    if number not in episodes:
        raise ValueError(f'{bag} has no episode {number} (it has {sorted(episodes)})')
    return number, episodes[number]


def _save(fig, path):
    import matplotlib.pyplot as plt
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    print(f'wrote {path}')


def _field(args):
    # The half length and half width (m) of the field the bag was recorded on.
    for name in ('field_length', 'field_width'):
        value = getattr(args, name)
        if not 0.0 < value < float('inf'):
            raise ValueError(f"--{name.replace('_', '-')} must be a positive length in m")
    return 0.5 * args.field_length, 0.5 * args.field_width


def trajectory(args):
    """Draw one episode of a bag."""
    from ..figures import trajectory_figure
    half_length, half_width = _field(args)
    number, record = _episode(args.bag, args.episode)
    score = score_episode(record['states'], FitnessConfig(), half_length, half_width)
    name = os.path.basename(os.path.normpath(args.bag))
    _save(trajectory_figure(record['states'], score, half_length, half_width,
                            title=f'{name}, episode {number}'), args.output)


def animation(args):
    """Animate one episode of a bag."""
    from ..figures import write_animation
    half_length, half_width = _field(args)
    _, record = _episode(args.bag, args.episode)
    frames = write_animation(record['states'], args.output, half_length, half_width,
                             every=args.every)
    print(f'wrote {args.output} ({frames} frames)')


def history(args):
    """Draw fitness curves."""
    from ..figures import history_figure
    _save(history_figure(args.csv, args.labels), args.output)


def graph(args):
    """Draw a genome, and write its DOT."""
    from ..figures import genome_dot, genome_figure, node_entries
    document = genomes.load(args.genome)
    visits = None
    if args.bag:
        visits = Counter()
        for record in read_episodes(args.bag).values():
            visits.update(node_entries([node_id for _, node_id, _ in record['active']]))
    if args.dot:
        write_text_atomic(args.dot, genome_dot(document, visits))
        print(f'wrote {args.dot}')
    _save(genome_figure(document, visits), args.output)


def contact(args):
    """Replay the top 5 elites of a run on its first held-out episode and draw them."""
    from ..figures import contact_sheet
    run = RunSettings.from_config(load_config(os.path.join(args.run, 'config.yaml')),
                                  os.path.join(args.run, 'config.yaml'))
    episode = episodes_for(run.seed, TEST_STREAM, 0, 1, run.steps)
    settings = run.evaluation(test=True)
    world = WorldConfig.from_mapping(settings.world)
    panels = []
    for rank in range(1, 6):
        path = os.path.join(args.run, 'elites', f'elite_{rank}.json')
        if not os.path.isfile(path):
            break
        states, score, _ = play_episodes(genomes.load(path), episode, settings)[0]
        panels.append((states, score, f'elite {rank}'))
    if not panels:
        raise ValueError(f'{args.run} has no elites/elite_1.json')
    _save(contact_sheet(panels, 0.5 * world.field_length, 0.5 * world.field_width),
          args.output)


def _field_arguments(sub):
    # A bag holds the states, not the field they were played on: the simulator's settings.
    for name in ('field_length', 'field_width'):
        sub.add_argument(f"--{name.replace('_', '-')}", type=float,
                         default=getattr(WorldConfig, name),
                         help=f"the simulator's {name} (m) when the bag was recorded "
                              '(default: %(default)s)')


def parser():
    """Return the argument parser of `plot`."""
    p = argparse.ArgumentParser(prog='ros2 run fgnp_evolver plot', description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest='command', required=True)
    t = sub.add_parser('trajectory', help='Fig. 4-style picture of an episode in a bag')
    t.add_argument('bag')
    t.add_argument('-o', '--output', required=True)
    t.add_argument('--episode', type=int)
    _field_arguments(t)
    t.set_defaults(handler=trajectory)
    a = sub.add_parser('animation', help='animated GIF of an episode in a bag')
    a.add_argument('bag')
    a.add_argument('-o', '--output', required=True)
    a.add_argument('--episode', type=int)
    a.add_argument('--every', type=int, default=4, help='steps per frame')
    _field_arguments(a)
    a.set_defaults(handler=animation)
    h = sub.add_parser('history', help='fitness curves of one or more runs')
    h.add_argument('csv', nargs='+')
    h.add_argument('-o', '--output', required=True)
    h.add_argument('--labels', nargs='+')
    h.set_defaults(handler=history)
    g = sub.add_parser('graph', help='drawing of a genome')
    g.add_argument('genome')
    g.add_argument('-o', '--output', required=True)
    g.add_argument('--dot', help='also write Graphviz DOT here')
    g.add_argument('--bag', help='highlight the nodes that ran in this bag')
    g.set_defaults(handler=graph)
    c = sub.add_parser('contact-sheet', help='the top 5 elites of a run on a held-out episode')
    c.add_argument('run')
    c.add_argument('-o', '--output', required=True)
    c.set_defaults(handler=contact)
    return p


def main(argv=None):
    """Run one plot command; exit status 2 with one line for bad input."""
    args = parser().parse_args(sys.argv[1:] if argv is None else argv)
    if args.command == 'animation' and args.every < 1:
        print('error: --every must be at least 1', file=sys.stderr)
        return 2
    try:
        args.handler(args)
    except (OSError, ValueError, KeyError) as error:
        print(f'error: {error}', file=sys.stderr)
        return 2
    return 0


if __name__ == '__main__':
    sys.exit(main())
