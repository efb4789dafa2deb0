"""Third-party processing node types register through an entry point and run in a genome."""

import json
import os
import subprocess
import sys
import textwrap

import pytest

PLUGIN_SOURCE = """
    # A third-party processing node: spin in place, to the left.
    from fgnp_controller.nodes import CommandChange, ProcessingNode


    class SpinInPlace(ProcessingNode):
        type_name = 'spin_in_place'
        params_schema = {'type': 'object', 'additionalProperties': False,
                         'properties': {'rate': {'type': 'number'}}}

        def act(self, observation):
            return CommandChange(speed=0.0, steering=self.params.get('rate', 0.3))
"""

RUN_SOURCE = """
    import json, sys
    from fgnp_controller import genome as genomes
    from fgnp_controller.episode import run_episode
    from fgnp_controller.interpreter import Program
    from fgnp_sim.world import World
    document = genomes.empty_genome()
    document['nodes'] = [
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': sys.argv[1], 'time': 3, 'next': 1, 'params': {'rate': 0.2}},
    ]
    try:
        genomes.validate(document)
    except genomes.GenomeError as error:
        print(json.dumps({'error': str(error)}))
        sys.exit(0)
    states = run_episode(World(), Program(document), 1, 1, 60)
    print(json.dumps({'angular': [s.command_angular for s in states[1:]],
                      'moved': abs(states[-1].robot_x - states[0].robot_x)}))
"""

PLUGIN = textwrap.dedent(PLUGIN_SOURCE)
RUN = textwrap.dedent(RUN_SOURCE)


@pytest.fixture
def plugin_path(tmp_path):
    """Install a plugin distribution the way pip does: a module plus its dist-info."""
    (tmp_path / 'fgnp_test_plugin.py').write_text(PLUGIN)
    (tmp_path / 'fgnp_broken_plugin.py').write_text('raise ImportError("deliberately")\n')
    for name, entry in (('fgnp_test_plugin', 'spin_in_place = fgnp_test_plugin:SpinInPlace'),
                        ('fgnp_broken_plugin', 'broken_node = fgnp_broken_plugin:Node')):
        info = tmp_path / f'{name}-0.1.dist-info'
        info.mkdir()
        (info / 'METADATA').write_text(f'Metadata-Version: 2.1\nName: {name}\nVersion: 0.1\n')
        (info / 'entry_points.txt').write_text(
            f'[fgnp_controller.processing_nodes]\n{entry}\n')
    return tmp_path


def run(plugin_path, node_type):
    env = dict(os.environ)
    env['PYTHONPATH'] = f"{plugin_path}{os.pathsep}{env.get('PYTHONPATH', '')}"
    result = subprocess.run([sys.executable, '-c', RUN, node_type], capture_output=True,
                            text=True, env=env, timeout=120)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout.strip().splitlines()[-1])


def test_a_registered_type_runs_in_a_genome(plugin_path):
    result = run(plugin_path, 'spin_in_place')
    assert 'error' not in result, result
    assert result['angular'] == [pytest.approx(0.2 * 10.0)] * 60
    assert result['moved'] < 0.01  # speed 0: it turns in place


def test_without_the_plugin_installed_the_type_is_unknown(tmp_path):
    result = run(tmp_path, 'spin_in_place')
    assert "unknown node type 'spin_in_place'" in result['error']


def test_a_broken_plugin_is_reported_and_does_not_break_the_others(plugin_path):
    result = run(plugin_path, 'broken_node')
    assert 'failed to load: deliberately' in result['error']
    assert 'error' not in run(plugin_path, 'spin_in_place')
