"""The bringup launch file, read as source (launch is not on PyPI): what it starts exists."""

import ast
import os

from ament_index_python.packages import get_package_prefix, get_package_share_directory
from fgnp_controller.controller_node import SETTINGS as CONTROLLER_SETTINGS
from fgnp_sim.parameters import SETTINGS as SIM_SETTINGS
import pytest

LAUNCH = os.path.join(get_package_share_directory('fgnp_bringup'), 'launch',
                      'sim_and_controller.launch.py')
PARAMETERS = {('fgnp_sim', 'sim'): set(SIM_SETTINGS),
              ('fgnp_controller', 'run'): {s.name for s in CONTROLLER_SETTINGS}}
ROS_PARAMETERS = {'use_sim_time'}  # every rclpy node has it


def calls(tree, name):
    return [node for node in ast.walk(tree) if isinstance(node, ast.Call)
            and getattr(node.func, 'id', None) == name]


def keyword(call, name):
    return next(k.value for k in call.keywords if k.arg == name)


@pytest.fixture(scope='module')
def tree():
    with open(LAUNCH) as stream:
        return ast.parse(stream.read())


def test_every_node_is_an_installed_executable_with_known_parameters(tree):
    nodes = calls(tree, 'Node')
    assert {(keyword(n, 'package').value, keyword(n, 'executable').value)
            for n in nodes} == set(PARAMETERS)
    for node in nodes:
        package, executable = keyword(node, 'package').value, keyword(node, 'executable').value
        path = os.path.join(get_package_prefix(package), 'lib', package, executable)
        assert os.access(path, os.X_OK), path
        names = {key.value for parameters in keyword(node, 'parameters').elts
                 for key in parameters.keys}
        assert names <= PARAMETERS[(package, executable)] | ROS_PARAMETERS, names
        assert 'use_sim_time' in names


def test_every_argument_used_is_declared_and_the_documented_ones_exist(tree):
    declared = {c.args[0].value for c in calls(tree, 'DeclareLaunchArgument')}
    used = {c.args[0].value for c in calls(tree, 'LaunchConfiguration')}
    assert used == declared
    assert declared >= {'namespace', 'mode', 'genome', 'use_sim_time', 'record'}
    functions = [n.name for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)]
    assert functions == ['generate_launch_description']
