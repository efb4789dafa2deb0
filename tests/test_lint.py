"""The system tests keep the packages' style: ament_flake8 and ament_pep257 over tests/."""

import os

from ament_flake8.main import main_with_errors
from ament_pep257.main import main as pep257_main

HERE = os.path.dirname(os.path.abspath(__file__))


def test_flake8():
    rc, errors = main_with_errors(argv=[HERE])
    assert rc == 0, f'{len(errors)} code style errors:\n' + '\n'.join(errors)


def test_pep257():
    assert pep257_main(argv=[HERE]) == 0, 'docstring style errors (printed above)'
