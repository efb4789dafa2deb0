"""
A run directory and the reporters that fill it.

=================  ====================================================================
file               content
=================  ====================================================================
config.yaml        the resolved config of the run
best.json          the picked genome (evolution.final_pick: no wall contact on validation
                   first, then the validation mean), loadable by the controller as it is;
                   its `provenance` has training and validation fitness and wall contacts,
                   the pick's figures, breakdown, seed, config hash and generation
history.csv        per generation: best, mean and std training fitness, best so far, the
                   generation's pick on validation (mean, wall contacts) and the best so
                   far, evaluations, wall-clock
pick.csv           after the last generation: every finalist on the pick episodes (its
                   generation, validation and pick figures, which one was picked)
elites/            the top 5 of the last generation, elite_1.json (best) .. elite_5.json
checkpoint.json    everything --resume needs; rewritten atomically after every generation
test_report.*      the top elites on held-out episodes (JSON and Markdown)
=================  ====================================================================

Every file is written atomically (temporary file, then rename): a kill at any moment leaves
the previous version intact.
"""

import csv
import io
import os
import sys

from fgnp_controller import genome as genomes
from fgnp_controller.jsonio import (JsonError, read_json, schema_message, write_json_atomic,
                                    write_text_atomic)
import yaml

from .config import ConfigError, read_yaml_mapping
from .evolution import (best_validation, chosen, EvolutionState, pick_episodes, Reporter,
                        validation_episodes)
from .settings import RunSettings

CHECKPOINT_FORMAT = 'fgnp-checkpoint'
CHECKPOINT_VERSION = 1
HISTORY_FIELDS = ('generation', 'best_fitness', 'mean_fitness', 'std_fitness',
                  'best_ever_fitness', 'validation_fitness', 'validation_wall_contacts',
                  'best_validation_fitness', 'best_validation_wall_contacts', 'evaluations',
                  'elapsed_s')
PICK_FIELDS = ('finalist', 'generation', 'validation_fitness', 'validation_wall_contacts',
               'pick_fitness', 'pick_wall_contacts', 'pick_mean_distance', 'pick_wall_share',
               'picked')


class RunDirectoryError(RuntimeError):
    """A run directory that cannot be used as asked (exists, or holds no checkpoint)."""


def write_failure(error, out=None):
    """
    Return the one line that says a run could not write its files, and how to go on.

    Disk full, a file-size limit, a directory made read-only: the files written so far are
    whole (every write is atomic) and the checkpoint is the last one that fitted.
    """
    where = f' {error.filename}' if getattr(error, 'filename', None) else ''
    line = f'error: cannot write{where}: {error.strerror or error}'
    if out:
        line += f' (the run so far is kept: --resume {out} goes on once it can be written)'
    return line


def prepare(directory, force=False):
    """Create a fresh run directory; refuse a non-empty one unless `force`."""
    if os.path.isdir(directory) and os.listdir(directory) and not force:
        raise RunDirectoryError(f'{directory} exists and is not empty: use --resume to go on '
                                'with it, or --force to overwrite it')
    try:
        os.makedirs(os.path.join(directory, 'elites'), exist_ok=True)
    except OSError as error:  # a file where a directory is wanted, no permission, ...
        raise RunDirectoryError(f'cannot make the run directory {directory}: '
                                f'{error.strerror or error}') from None


def save_checkpoint(directory, settings, state):
    """Write checkpoint.json atomically."""
    write_json_atomic(os.path.join(directory, 'checkpoint.json'), {
        'format': CHECKPOINT_FORMAT, 'version': CHECKPOINT_VERSION,
        'config': settings.config, 'config_hash': settings.config_hash,
        'state': state.to_dict()})


_INT = {'type': 'integer', 'minimum': 0}
_NUMBER = {'type': 'number'}
_SCORED = {'type': 'object', 'required': ['genome', 'fitness', 'generation'],
           'properties': {'genome': {'type': 'object'}, 'fitness': _NUMBER,
                          'generation': _INT, 'breakdown': {'type': 'object'}}}
STATE_SCHEMA = {
    'type': 'object',
    'required': ['generation', 'population', 'rng_state', 'history', 'evaluations'],
    'additionalProperties': False,
    'properties': {
        'generation': _INT,
        'population': {'type': 'array', 'minItems': 2, 'items': {'type': 'object'}},
        'rng_state': {
            'type': 'object', 'required': ['bit_generator', 'state', 'has_uint32', 'uinteger'],
            'properties': {
                'bit_generator': {'const': 'PCG64'},
                'state': {'type': 'object', 'required': ['state', 'inc'],
                          'properties': {'state': _INT, 'inc': _INT}},
                'has_uint32': {'enum': [0, 1]}, 'uinteger': _INT}},
        'best': {'oneOf': [{'type': 'null'}, _SCORED]},
        'history': {'type': 'array', 'items': {
            'type': 'object', 'required': ['generation', 'best_fitness', 'evaluations']}},
        'evaluations': _INT,
        'stagnant': _INT,
        'elapsed': {'type': 'number', 'minimum': 0},
        'elites': {'type': 'array', 'items': _SCORED},
        'tells': {'type': 'array', 'items': {'type': 'array', 'items': _NUMBER}},
        'finalists': {'type': 'array', 'items': _SCORED},
        'pick': {'type': 'array', 'items': {'type': 'object'}},
        'picked': {'oneOf': [{'type': 'null'}, _SCORED]},
        'pick_mode': {'enum': [None, 'test', 'training']},
    },
}


def _state_problem(fields, settings):
    """Say where and why a checkpoint's state cannot be resumed, or None."""
    import jsonschema
    error = jsonschema.exceptions.best_match(
        jsonschema.Draft202012Validator(STATE_SCHEMA).iter_errors(fields))
    if error is not None:
        where = ''.join(f'[{p}]' if isinstance(p, int) else f'.{p}'
                        for p in error.absolute_path)
        return f'$.state{where}: {schema_message(error)}'
    if len(fields['history']) != fields['generation']:
        return (f"$.state.history: {len(fields['history'])} rows for generation "
                f"{fields['generation']}")
    if len(fields['population']) != settings.population:
        return (f"$.state.population: {len(fields['population'])} individuals, the config "
                f'has {settings.population}')
    if fields['generation'] > 0 and fields.get('best') is None:
        return '$.state.best: missing after the first generation'
    try:
        import numpy as np
        np.random.default_rng().bit_generator.state = fields['rng_state']
    except (TypeError, ValueError, KeyError, OverflowError) as error:
        return f'$.state.rng_state: {error}'
    genomes_at = [(f'$.state.population[{k}]', g) for k, g in enumerate(fields['population'])]
    if fields.get('best'):
        genomes_at.append(('$.state.best.genome', fields['best']['genome']))
    for key in ('elites', 'finalists'):
        genomes_at += [(f'$.state.{key}[{k}].genome', e['genome'])
                       for k, e in enumerate(fields.get(key, []))]
    if fields.get('picked'):
        genomes_at.append(('$.state.picked.genome', fields['picked']['genome']))
    for where, genome in genomes_at:
        try:
            genomes.validate(genome)
        except genomes.GenomeError as error:
            return f'{where}: {error}'
    problem = _layout_problem(fields, settings)
    if problem:
        return problem
    if settings.optimizer == 'cmaes':
        if len(fields.get('tells', [])) != fields['generation']:
            return (f"$.state.tells: {len(fields.get('tells', []))} fitness lists for "
                    f"generation {fields['generation']}")
        from .neuroevolution import ReplayError, resumed_strategy
        try:
            resumed_strategy(settings, EvolutionState(**fields))
        except ReplayError as error:
            return f'$.state.tells: {error}'
    return None


RESUME_MAY_CHANGE = ('generations', 'backend', 'workers', 'ros', 'cluster')


def settled_config(config, may_change=RESUME_MAY_CHANGE):
    """Return what a resume keeps of a config: all but what it may change."""
    # By default it may run longer, or elsewhere (commands.evolve.resolve).
    return {k: v for k, v in config.items() if k not in may_change}


def start_or_resume(directory, settings, may_change=RESUME_MAY_CHANGE):
    """
    Return the state to go on from in run directory `directory`, or None for a fresh run.

    A checkpoint there is resumed when its config is `settings`' but for the keys in
    `may_change`, else refused (RunDirectoryError); without one the directory is prepared.
    """
    if not os.path.isfile(os.path.join(directory, 'checkpoint.json')):
        prepare(directory, force=True)
        return None
    saved, state = load_checkpoint(directory)
    if settled_config(saved.config, may_change) != settled_config(settings.config, may_change):
        raise RunDirectoryError(f'{directory} was started with another config (one of them '
                                'was edited): remove it, or resume it with its own')
    return state


def _layout(genome):
    return [(node['id'], node['type']) for node in genome['nodes']]


def _layout_problem(fields, settings):
    # Algorithm 2 breeds node by node: every individual has the config's node set, in one
    # layout. Tells belong to CMA-ES alone.
    if settings.optimizer == 'cmaes':
        return None
    if fields.get('tells'):
        return ("$.state.tells: a CMA-ES run's fitness lists, but the config's optimizer is "
                'gnp (was $.config.optimizer edited?)')
    population = fields['population']
    first = _layout(population[0])
    for k, genome in enumerate(population[1:], start=1):
        if _layout(genome) != first:
            return (f'$.state.population[{k}]: a layout of nodes other than '
                    "$.state.population[0]'s")
    counts = {}
    for _, kind in first:
        if kind != 'start':
            counts[kind] = counts.get(kind, 0) + 1
    wanted = {kind: n for kind, n in settings.genome.instances.items() if n}
    if counts != wanted:
        return (f'$.state.population[0]: its node set {dict(sorted(counts.items()))} is not '
                f"the config's genome.instances {dict(sorted(wanted.items()))}")
    return None


def load_checkpoint(directory):
    """Read and check a run's checkpoint; return (RunSettings, EvolutionState)."""
    path = os.path.join(directory, 'checkpoint.json')
    if not os.path.isfile(path):
        raise RunDirectoryError(f'{directory} has no checkpoint.json to resume from')
    try:
        document = read_json(path)
    except JsonError as error:
        raise RunDirectoryError(f'cannot resume: {error}') from None
    if not isinstance(document, dict) or document.get('format') != CHECKPOINT_FORMAT or \
            document.get('version') != CHECKPOINT_VERSION:
        raise RunDirectoryError(f'{path} is not an FGNP checkpoint (version 1)')
    try:
        settings = RunSettings.from_config(document.get('config'), '$.config') \
            if isinstance(document.get('config'), dict) else None
    except ConfigError as error:
        raise RunDirectoryError(f'{path} is damaged: {error}') from None
    if settings is None:
        raise RunDirectoryError(f'{path} is damaged: $.config: not a mapping')
    fields = document.get('state')
    problem = _state_problem(fields, settings) if isinstance(fields, dict) else \
        '$.state: not an object'
    if problem:
        raise RunDirectoryError(f'{path} is damaged: {problem}')
    recorded = os.path.join(directory, 'config.yaml')
    if os.path.isfile(recorded):
        try:
            if settled_config(read_yaml_mapping(recorded)) != settled_config(settings.config):
                raise RunDirectoryError(f"{path}: its config is not the run's {recorded} (one "
                                        'of them was edited): resume refused')
        except ConfigError as error:
            raise RunDirectoryError(f'cannot resume: {error}') from None
    return settings, EvolutionState(**fields)


def best_genome(settings, state):
    """Return best.json: the picked (else the best so far) genome with its provenance."""
    entry = chosen(state)
    best = dict(entry['genome'])
    best['provenance'] = {
        'fitness': entry['fitness'], 'breakdown': entry['breakdown'],
        'validation_fitness': best_validation(entry),
        'validation_wall_contacts': entry.get('validation_wall_contacts'),
        'validation_episodes': len(validation_episodes(settings)),
        'pick': entry.get('pick'), 'pick_episodes': len(pick_episodes(settings)) if
        entry.get('pick') else 0, 'pick_mode': state.pick_mode if entry.get('pick') else None,
        'generation': entry['generation'], 'seed': settings.seed,
        'config_hash': settings.config_hash, 'wall_contacts': entry['wall_contacts'],
        'episodes': settings.episodes, 'steps': settings.steps,
        'made_by': 'ros2 run fgnp_evolver evolve'}
    return best


def history_csv(history, fields=HISTORY_FIELDS):
    """Return history rows (or other rows of `fields`) as CSV text."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=fields, lineterminator='\n')
    writer.writeheader()
    for row in history:
        writer.writerow({k: row.get(k, '') for k in fields})
    return buffer.getvalue()


class RunDirectoryReporter(Reporter):
    """Write config, best, history, elites and the checkpoint after every generation."""

    def __init__(self, directory):
        """Write into `directory` (prepared, or resumed)."""
        self.directory = directory

    def start(self, settings, state):
        """Record the resolved config."""
        write_text_atomic(os.path.join(self.directory, 'config.yaml'),
                          yaml.safe_dump(settings.config, sort_keys=False))

    def generation(self, settings, state, row):
        """Rewrite the generation's files, checkpoint last."""
        join = os.path.join
        write_json_atomic(join(self.directory, 'best.json'), best_genome(settings, state))
        write_text_atomic(join(self.directory, 'history.csv'), history_csv(state.history))
        if state.pick:
            write_text_atomic(join(self.directory, 'pick.csv'),
                              history_csv(state.pick, PICK_FIELDS))
        os.makedirs(join(self.directory, 'elites'), exist_ok=True)
        for rank, elite in enumerate(state.elites[:5], start=1):
            document = dict(elite['genome'])
            document['provenance'] = {'rank': rank, 'fitness': elite['fitness'],
                                      'breakdown': elite['breakdown'],
                                      'generation': elite['generation'],
                                      'seed': settings.seed,
                                      'config_hash': settings.config_hash}
            write_json_atomic(join(self.directory, 'elites', f'elite_{rank}.json'), document)
        save_checkpoint(self.directory, settings, state)


class ProgressReporter(Reporter):
    """A progress bar on a terminal (generation, best, mean, ETA), plain lines otherwise."""

    def __init__(self, stream=None):
        """Report to `stream` (default stderr)."""
        self.stream = stream or sys.stderr
        self.bar = None

    def start(self, settings, state):
        """Open the bar, or say where the run starts."""
        if self.stream.isatty():
            from tqdm import tqdm
            self.bar = tqdm(total=settings.generations, initial=state.generation,
                            desc='evolve', unit='gen', file=self.stream)
        elif state.generation:
            print(f'resuming at generation {state.generation}', file=self.stream)

    def generation(self, settings, state, row):
        """Advance the bar, or print one line."""
        if self.bar is not None:
            self.bar.set_postfix(best=f"{row['best_fitness']:.1f}",
                                 mean=f"{row['mean_fitness']:.1f}")
            self.bar.update(1)
        else:
            print(f"generation {row['generation'] + 1}/{settings.generations}: best "
                  f"{row['best_fitness']:.1f}, mean {row['mean_fitness']:.1f}, std "
                  f"{row['std_fitness']:.1f}, evaluations {row['evaluations']}, "
                  f"{row['elapsed_s']:.1f} s", file=self.stream, flush=True)

    def finish(self, settings, state):
        """Close the bar."""
        if self.bar is not None:
            self.bar.close()


def write_test_report(directory, rows):
    """Write test_report.json and test_report.md; return the Markdown table."""
    write_json_atomic(os.path.join(directory, 'test_report.json'), {'elites': rows})
    lines = ['| individual | training fitness | validation fitness | test fitness '
             '| wall contacts | steps within 15 cm of a wall | mean distance (m) '
             '| steps within 10 cm | speed matched |',
             '| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |']
    for row in rows:
        name = 'best.json' if row['rank'] == 'best' else f"elite {row['rank']}"
        validation = row.get('validation_fitness')
        validation = '-' if validation is None else f'{validation:.1f}'
        lines.append(f"| {name} | {row['training_fitness']:.1f} | {validation} "
                     f"| {row['fitness']:.1f} | {row['wall_contacts']} "
                     f"| {100 * row.get('wall_share', 0.0):.1f} % "
                     f"| {row['mean_distance']:.3f} | {100 * row['near_share']:.1f} % "
                     f"| {100 * row.get('speed_share', 0.0):.1f} % |")
    episodes = rows[0]['test_episodes'] if rows else 0
    table = '\n'.join(lines)
    text = (f'# Held-out test of best.json and the top elites\n\n{episodes} held-out episodes '
            'each (seeds never used in training or validation), controller test mode '
            '(epsilon-greedy, online learning). Fitness and the shares are means per '
            f'episode; wall contacts are summed.\n\n'
            f'{table}\n')
    write_text_atomic(os.path.join(directory, 'test_report.md'), text)
    return table


def history_without_time(path):
    """Return a history.csv's text without its wall-clock column."""
    with open(path) as stream:
        rows = list(csv.DictReader(stream))
    fields = [f for f in rows[0] if f != 'elapsed_s']
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=fields, lineterminator='\n',
                            extrasaction='ignore')
    writer.writeheader()
    writer.writerows(rows)
    return buffer.getvalue()
