"""The small `ros2` command for pip installs: `run`, `pkg executables`, and refusals."""

import os
import shutil
import subprocess
import sys

from conftest import REPO
import pytest

SHIM = os.path.join(REPO, 'tools', 'ros2')


def ros2(*args, timeout=60):
    return subprocess.run([sys.executable, SHIM, *args], capture_output=True, text=True,
                          timeout=timeout)


def test_pkg_executables_of_one_package():
    result = ros2('pkg', 'executables', 'fgnp_sim')
    assert result.returncode == 0, result.stderr
    assert 'fgnp_sim sim' in result.stdout.splitlines()


def test_pkg_executables_of_all_packages_lists_ours():
    result = ros2('pkg', 'executables')
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert 'fgnp_sim sim' in lines
    assert lines == sorted(lines)


def test_pkg_executables_full_path_is_under_lib():
    result = ros2('pkg', 'executables', '--full-path', 'fgnp_sim')
    paths = result.stdout.splitlines()
    sim = [p for p in paths if p.endswith(os.path.join('lib', 'fgnp_sim', 'sim'))]
    assert len(sim) == 1 and os.access(sim[0], os.X_OK)
    assert all(os.path.isabs(p) for p in paths)


def test_run_resolves_lib_package_executable_and_passes_arguments(tmp_path):
    # A package of our own making in a prefix of its own, found through the ament index.
    prefix = tmp_path / 'prefix'
    (prefix / 'share' / 'ament_index' / 'resource_index' / 'packages').mkdir(parents=True)
    (prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' / 'demo_pkg').touch()
    lib = prefix / 'lib' / 'demo_pkg'
    lib.mkdir(parents=True)
    tool = lib / 'echo_args'
    tool.write_text('#!/bin/sh\necho "args: $*"\nexit 7\n')
    tool.chmod(0o755)
    env = dict(os.environ, AMENT_PREFIX_PATH=f"{prefix}:{os.environ['AMENT_PREFIX_PATH']}")
    result = subprocess.run([sys.executable, SHIM, 'run', 'demo_pkg', 'echo_args', 'a', '--b'],
                            capture_output=True, text=True, env=env, timeout=60)
    assert result.returncode == 7
    assert result.stdout.strip() == 'args: a --b'
    listed = subprocess.run([sys.executable, SHIM, 'pkg', 'executables', 'demo_pkg'],
                            capture_output=True, text=True, env=env, timeout=60)
    assert listed.stdout.splitlines() == ['demo_pkg echo_args']


@pytest.mark.parametrize('args, words', [
    (['run', 'fgnp_sim', 'no_such_tool'], "no executable 'no_such_tool'"),
    (['run', 'no_such_package', 'sim'], "package 'no_such_package' not found"),
    (['run', 'fgnp_sim'], 'usage'),
    (['topic', 'list'], "'ros2 topic' needs a full ROS 2 install"),
    (['bag', 'info', 'x'], "'ros2 bag' needs a full ROS 2 install"),
    (['pkg', 'list'], 'need a full ROS 2 install'),
])
def test_unavailable_or_wrong_calls_say_so_in_one_line(args, words):
    result = ros2(*args)
    assert result.returncode == 2
    assert words in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert 'Traceback' not in result.stderr


def test_installed_ros2_on_path_is_this_one_or_a_real_one():
    found = shutil.which('ros2')
    assert found is not None
    result = subprocess.run([found, 'pkg', 'executables', 'fgnp_sim'], capture_output=True,
                            text=True, timeout=60)
    assert 'fgnp_sim sim' in result.stdout.splitlines()
