#!/usr/bin/env bash
# Run every test: each package's tests with `colcon test` (unit, node and linter tests),
# then the cross-package system tests in tests/ with pytest. Prints both results and a
# total line; fails if anything failed.
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"
source scripts/env.sh  # before `set -u`: colcon's setup scripts read unset variables
set -uo pipefail

# Keep test traffic on this machine, and off the domain of any ROS graph a user runs.
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export ROS_DOMAIN_ID=${FGNP_TEST_DOMAIN_ID:-$(( $$ % 90 + 10 ))}
export PYTHONDONTWRITEBYTECODE=1

echo "== colcon test (packages) =="
rm -f build/*/pytest.xml build/system_tests/pytest.xml
colcon test $FGNP_COLCON_ARGS --executor sequential --event-handlers console_direct- \
  --pytest-args -p no:cacheprovider
colcon test-result --verbose
colcon_status=$?

echo "== pytest tests/ (system) =="
# Kept out of build/, where `colcon test-result` would count it with the packages' results.
system_xml=log/system_tests/pytest.xml
mkdir -p log/system_tests
rm -f "$system_xml"
python -m pytest tests -p no:cacheprovider --junitxml="$system_xml"
system_status=$?

python scripts/test_summary.py build/*/pytest.xml "$system_xml"
summary_status=$?
if [ $colcon_status -ne 0 ] || [ $system_status -ne 0 ] || [ $summary_status -ne 0 ]; then
  exit 1
fi
