"""The benchmark command at tiny sizes: it produces every figure (no figure is judged)."""

import json
import subprocess


def test_bench_produces_every_figure(tmp_path):
    out = tmp_path / 'bench.json'
    result = subprocess.run(['ros2', 'run', 'fgnp_evolver', 'bench', '--tiny', '--json',
                             str(out)], capture_output=True, text=True, timeout=600,
                            cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    figures = json.loads(out.read_text())
    cores = figures['machine']['cores']
    assert figures['engine_limit_steps_per_s'] > 0
    local = figures['local']
    for key in ('steps_per_s_1_process', f'steps_per_s_{cores}_processes',
                'ratio_to_engine_per_core', 'scaling_1_to_all_cores'):
        assert local[key] > 0, key
    ros = figures['ros']
    assert ros['dds_limit_round_trips_per_s'] > 0
    assert set(ros['steps_per_s_per_pair']) == set(ros['ratio_to_dds_limit_per_pair']) == \
        {'1', '2'}
    assert figures['evolver_peak_rss_mb_population_200'] > 0
    assert figures['paper_scale']['extrapolated_s'] > 0
    assert 'extrapolated' in figures['paper_scale']['label']
    for words in ('engine limit', 'local evaluation, 1 process', 'DDS limit',
                  'ros backend, 2 worker pair(s)', 'peak RSS', 'paper-scale'):
        assert words in result.stdout
