"""The code outside the packages keeps their style: ament_flake8 and ament_pep257."""

import os

from ament_flake8.main import main_with_errors
from ament_pep257.main import main as pep257_main

HERE = os.path.dirname(os.path.abspath(__file__))
PLACES = [HERE, os.path.join(HERE, '..', 'scripts')]  # the system tests, the build scripts


def test_flake8():
    rc, errors = main_with_errors(argv=PLACES)
    assert rc == 0, f'{len(errors)} code style errors:\n' + '\n'.join(errors)


def test_pep257():
    assert pep257_main(argv=PLACES) == 0, 'docstring style errors (printed above)'
