"""Every import of a package's modules and tests maps to a dependency its package.xml declares."""

import ast
import os
import sys
import xml.etree.ElementTree as ElementTree

from conftest import REPO
import pytest
import yaml

PACKAGES = ('fgnp_sim', 'fgnp_controller', 'fgnp_evolver')
# Python module -> rosdep key (Debian's python3-* packages, or the pip keys of rosdep/).
ROSDEP_KEYS = {
    'numpy': 'python3-numpy', 'yaml': 'python3-yaml', 'jsonschema': 'python3-jsonschema',
    'fastjsonschema': 'python3-fastjsonschema',
    'tqdm': 'python3-tqdm', 'matplotlib': 'python3-matplotlib',
    'networkx': 'python3-networkx', 'scipy': 'python3-scipy', 'PIL': 'python3-pil',
    'pytest': 'python3-pytest', 'pymunk': 'python3-pymunk-pip',
    'rosbags': 'python3-rosbags-pip', 'foxglove': 'python3-foxglove-sdk-pip',
    'cma': 'python3-cma-pip', 'mcap': 'python3-mcap-pip',
}
# Imported only inside `except ImportError`, with the way to install it in the message.
OPTIONAL = {'dask'}
# ROS packages whose Python module has the package's name.
ROS_PACKAGES = {'rclpy', 'rcl_interfaces', 'geometry_msgs', 'std_msgs', 'rosgraph_msgs',
                'nav_msgs', 'visualization_msgs', 'tf2_msgs',
                'ament_index_python', 'ament_flake8', 'ament_pep257', 'fgnp_msgs',
                'fgnp_sim', 'fgnp_controller', 'fgnp_evolver'}


def imported_modules(directory):
    """Return the top-level modules imported by the Python files below a directory."""
    modules = set()
    for path, _, files in os.walk(directory):
        for name in files:
            if name.endswith('.py'):
                with open(os.path.join(path, name)) as stream:
                    tree = ast.parse(stream.read())
                for node in ast.walk(tree):
                    if isinstance(node, ast.Import):
                        modules |= {alias.name.split('.')[0] for alias in node.names}
                    elif isinstance(node, ast.ImportFrom) and node.level == 0:
                        modules.add(node.module.split('.')[0])
    return modules - set(sys.stdlib_module_names)


def declared(package, *tags):
    """Return the dependency names of the given tags in a package.xml."""
    root = ElementTree.parse(os.path.join(REPO, 'src', package, 'package.xml')).getroot()
    return {element.text.strip() for tag in tags for element in root.iter(tag)}


def key_of(module):
    if module in ROS_PACKAGES:
        return module
    return ROSDEP_KEYS.get(module, f'(no rosdep key known for {module})')


@pytest.mark.parametrize('package', PACKAGES)
def test_every_import_of_the_modules_is_an_exec_dependency(package):
    modules = imported_modules(os.path.join(REPO, 'src', package, package)) - OPTIONAL
    keys = {key_of(m) for m in modules} - {package}
    assert keys <= declared(package, 'exec_depend', 'depend'), \
        sorted(keys - declared(package, 'exec_depend', 'depend'))


@pytest.mark.parametrize('package', PACKAGES)
def test_every_import_of_the_tests_is_a_dependency(package):
    modules = imported_modules(os.path.join(REPO, 'src', package, 'test'))
    keys = {key_of(m) for m in modules} - {package}
    have = declared(package, 'exec_depend', 'depend', 'test_depend')
    assert keys <= have, sorted(keys - have)
    # pytest.ini asks for timeouts: without pytest-timeout pytest only warns and they vanish.
    assert 'python3-pytest-timeout' in declared(package, 'test_depend')


def test_the_pip_keys_are_defined_by_the_shipped_rosdep_file():
    with open(os.path.join(REPO, 'rosdep', 'fgnp.yaml')) as stream:
        rules = yaml.safe_load(stream)
    used = {key for package in PACKAGES
            for key in declared(package, 'exec_depend', 'depend', 'test_depend')
            if key.endswith('-pip')}
    assert used and used <= set(rules)
    for key in used:
        for system in ('debian', 'ubuntu'):
            assert rules[key][system]['pip']['packages'], key
