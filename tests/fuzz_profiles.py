"""
Hypothesis profiles of the fuzz tests: a CI sample, or the dedicated 10,000-case run.

`make fuzz` sets FGNP_FUZZ=full: at least 10,000 generated cases per target. `make test`
runs the `ci` sample of the same tests. Both are derandomised (the cases follow from the test
names), so a failure is reproduced by running the same command again.
"""

import os

from hypothesis import HealthCheck, settings

settings.register_profile('ci', max_examples=60, deadline=None, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow,
                                                 HealthCheck.function_scoped_fixture])
settings.register_profile('full', max_examples=10000, deadline=None, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow,
                                                 HealthCheck.function_scoped_fixture])
PROFILE = os.environ.get('FGNP_FUZZ', 'ci')
settings.load_profile(PROFILE)
