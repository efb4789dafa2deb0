"""Genome documents: validation with JSON paths, round trips, random genomes."""

import copy
import json
import os

from fgnp_controller import genome as genomes, jsonio
import numpy as np
import pytest
import yaml

HERE = os.path.dirname(__file__)
EXAMPLE = os.path.join(HERE, '..', 'examples', 'example_pursuit_avoid.json')
CONFIG = os.path.join(HERE, '..', 'config')


@pytest.fixture
def example():
    return genomes.load(EXAMPLE)


def test_example_is_valid_and_small(example):
    assert example['format'] == 'fgnp-genome' and example['version'] == 1
    assert len(example['nodes']) < 12


def test_save_and_load_round_trip_losslessly(example, tmp_path):
    example['provenance'] = {'seed': 3, 'generation': 7, 'fitness': 4123.456789012345,
                             'config': {'population': 200}}
    path = tmp_path / 'g.json'
    genomes.save(path, example)
    again = genomes.load(path)
    assert again == example
    assert genomes.dumps(again) == path.read_text()


def random(seed, config='genome.yaml'):
    with open(os.path.join(CONFIG, config)) as stream:
        settings = yaml.safe_load(stream)
    return genomes.random_genome(settings['instances'], np.random.default_rng(seed),
                                 tuple(settings['time_range']))


@pytest.mark.parametrize('config', ['genome.yaml', 'genome_no_fuzzy_rl.yaml'])
def test_random_genomes_are_valid_and_seeded(config):
    first, again, other = random(1, config), random(1, config), random(2, config)
    assert first == again
    assert first != other
    genomes.validate(first)
    types = [n['type'] for n in first['nodes']]
    assert types.count('start') == 1
    assert ('fuzzy_rl' in types) == (config == 'genome.yaml')
    times = [n['time'] for n in first['nodes'] if 'time' in n]
    assert min(times) >= 1 and max(times) <= 5


def broken(example, change):
    document = copy.deepcopy(example)
    change(document)
    return document


def node(document, node_id):
    return next(n for n in document['nodes'] if n['id'] == node_id)


CASES = [
    ('dangling next', lambda d: node(d, 1).update(next=99), '$.nodes[1].next', 'unknown node'),
    ('dangling branch', lambda d: node(d, 2)['branches'].__setitem__(2, 42),
     '$.nodes[2].branches[2]', 'unknown node id 42'),
    ('no start', lambda d: d['nodes'].pop(0), '$.nodes', 'no start node'),
    ('two starts', lambda d: d['nodes'].append({'id': 50, 'type': 'start', 'next': 1}),
     '$.nodes[8]', 'second start'),
    ('wrong branch count', lambda d: node(d, 2)['branches'].pop(), '$.nodes[2].branches',
     'has 4 branches, got 3'),
    ('time zero', lambda d: node(d, 1).update(time=0), '$.nodes[1].time', 'minimum'),
    ('negative time', lambda d: node(d, 1).update(time=-3), '$.nodes[1].time', 'minimum'),
    ('fractional time', lambda d: node(d, 1).update(time=2.5), '$.nodes[1].time', 'integer'),
    ('nan time', lambda d: node(d, 1).update(time=float('nan')), '$.nodes[1].time', 'finite'),
    ('infinite gain', lambda d: d.update(steering_gain=float('inf')), '$.steering_gain',
     'finite'),
    ('unknown type', lambda d: node(d, 3).update(type='teleport'), '$.nodes[3].type',
     "unknown node type 'teleport'"),
    ('duplicate id', lambda d: node(d, 3).update(id=4), '$.nodes[4].id', 'duplicate node id'),
    ('to start', lambda d: node(d, 7).update(next=0), '$.nodes[7].next', 'start node'),
    ('missing time', lambda d: node(d, 7).pop('time'), '$.nodes[7]', "needs 'time'"),
    ('judgement with time', lambda d: node(d, 2).update(time=3), '$.nodes[2].time',
     "has no 'time'"),
    ('bad params', lambda d: node(d, 3).update(params={'range': 'far'}),
     '$.nodes[3].params.range', 'number'),
    ('unknown param', lambda d: node(d, 3).update(params={'colour': 1}), '$.nodes[3].params',
     'colour'),
    ('string id', lambda d: node(d, 3).update(id='three'), '$.nodes[3].id', 'integer'),
    ('wrong format', lambda d: d.update(format='neat'), '$.format', 'fgnp-genome'),
    ('newer version', lambda d: d.update(version=2), '$.version', '1'),
    ('extra key', lambda d: d.update(code='import os'), '$', 'code'),
    ('thresholds', lambda d: d['speed_thresholds'].pop(), '$.speed_thresholds',
     '4 speed levels need 3'),
    ('unsorted set', lambda d: d['judgement_sets']['ball_angle'][0].update(points=[1, 0, 2]),
     '$.judgement_sets.ball_angle[0].points', 'a <= b <= c'),
    ('unknown model', lambda d: d['fuzzy_rl'].update(model='nope'), '$.fuzzy_rl.model',
     "no installed Fuzzy-RL model 'nope'"),
    ('bad embedded model', lambda d: d['fuzzy_rl'].update(model={'format': 'x'}),
     '$.fuzzy_rl.model', 'format'),
    ('model path', lambda d: d['fuzzy_rl'].update(model='../../etc/passwd'),
     '$.fuzzy_rl.model', 'does not match'),
]


@pytest.mark.parametrize('name, change, path, words', CASES, ids=[c[0] for c in CASES])
def test_invalid_documents_name_the_path_of_the_first_problem(example, name, change, path,
                                                              words):
    document = broken(example, change)
    with pytest.raises(genomes.GenomeError) as caught:
        genomes.validate(document)
    assert caught.value.path == path
    assert words in str(caught.value)
    if name not in ('nan time', 'infinite gain'):
        with pytest.raises(genomes.GenomeError):  # the same through text
            genomes.loads(json.dumps(document))


@pytest.mark.parametrize('text, words', [
    ('{"nodes": [NaN]}', 'NaN is not a finite number'),
    ('{"steering_gain": Infinity}', 'Infinity is not a finite number'),
    ('{"nodes": [', 'not valid JSON'),
    ('[1, 2]', 'object'),
    ('"just a string"', 'object'),
    ('[' * 100000 + ']' * 100000, 'nesting is deeper'),
    ('{"a": ' * 70 + '1' + '}' * 70, 'nesting is deeper'),
    (b'\xff\xfe', 'UTF-8'),
])
def test_bad_text_gets_a_clear_error(text, words):
    with pytest.raises(genomes.GenomeError) as caught:
        genomes.loads(text)
    assert words in str(caught.value)


def test_huge_document_is_refused_before_parsing():
    with pytest.raises(genomes.GenomeError, match='larger than'):
        genomes.loads(' ' * (jsonio.MAX_BYTES + 1))


def test_missing_file_is_a_clear_error(tmp_path):
    with pytest.raises(genomes.GenomeError, match='cannot read'):
        genomes.load(tmp_path / 'absent.json')


def test_embedded_model_is_accepted(example):
    example['fuzzy_rl']['model'] = genomes.installed_model('pursuit_default').to_dict()
    genomes.validate(example)


def test_connection_genes_cover_every_connection(example):
    genes = genomes.connection_genes(example)
    branches = sum(len(n.get('branches', [])) for n in example['nodes'])
    nexts = sum('next' in n for n in example['nodes'])
    assert len(genes) == branches + nexts


def test_inlined_schema_judges_like_the_schema_with_references(example):
    import jsonschema
    with open(genomes.SCHEMA_PATH) as stream:
        schema = json.load(stream)
    inlined = genomes.inline_local_refs(schema)
    assert '$ref' not in json.dumps(inlined) and '$ref' in json.dumps(schema)
    bad_id, bad_next = copy.deepcopy(example), copy.deepcopy(example)
    bad_id['nodes'][2]['id'] = -4
    bad_next['nodes'][1]['next'] = 'x'
    for document in (example, bad_id, bad_next):
        original = [e.json_path for e in jsonschema.Draft202012Validator(schema)
                    .iter_errors(document)]
        assert [e.json_path for e in jsonschema.Draft202012Validator(inlined)
                .iter_errors(document)] == original
    with pytest.raises(genomes.GenomeError, match=r'^\$\.nodes\[2\]\.id'):
        genomes.validate(bad_id)


def test_genome_files_that_never_end_or_are_too_large_in_bytes_are_refused(tmp_path):
    from fgnp_controller.jsonio import JsonError, MAX_BYTES, parse_json
    with pytest.raises(genomes.GenomeError, match='not a regular file'):
        genomes.load('/dev/zero')
    # Characters under the limit, bytes over it: each of these takes 3 bytes in UTF-8.
    text = '"' + '\u20ac' * (MAX_BYTES // 3 + 1) + '"'
    assert len(text) < MAX_BYTES
    with pytest.raises(JsonError, match='larger than'):
        parse_json(text)
    with pytest.raises(JsonError, match='digit'):
        parse_json('{"a": ' + '9' * 5000 + '}')


def network_chain(count, rng):
    """Return a genome of `count` nodes: the start and a ring of network nodes."""
    from fgnp_controller.nodes.network import WEIGHT_COUNT
    document = genomes.empty_genome()
    document['nodes'] = [{'id': 0, 'type': 'start', 'next': 1}] + [
        {'id': k, 'type': 'network', 'time': 1, 'next': k % (count - 1) + 1,
         'params': {'weights': rng.uniform(-1.0, 1.0, WEIGHT_COUNT).round(3).tolist()}}
        for k in range(1, count)]
    return document


def test_a_genome_beyond_the_node_limit_is_refused_and_one_at_it_loads():
    rng = np.random.default_rng(4)
    at_limit = network_chain(genomes.MAX_NODES, rng)
    assert len(genomes.loads(json.dumps(at_limit))['nodes']) == genomes.MAX_NODES
    beyond = network_chain(genomes.MAX_NODES + 1, rng)
    with pytest.raises(genomes.GenomeError, match='at most 5,000'):
        genomes.loads(json.dumps(beyond))


@pytest.mark.parametrize('weights, words', [
    (['x'] + [0.0] * 100, "is not of type 'number'"), ([2000.0] + [0.0] * 100, 'maximum'),
    ([0.0] * 100, 'too short'), ([True] + [0.0] * 100, "is not of type 'number'"),
])
def test_bad_network_weights_are_explained_by_path_and_reason(weights, words):
    # The compiled fast check only passes good parameters; a bad one gets jsonschema's reason.
    document = network_chain(3, np.random.default_rng(0))
    document['nodes'][2]['params']['weights'] = weights
    with pytest.raises(genomes.GenomeError) as error:
        genomes.validate(document)
    assert str(error.value).startswith('$.nodes[2].params.weights') and words in str(error.value)
