"""
Add up JUnit XML results and print one `total: N passed, N failed, N skipped` line.

Usage: python scripts/test_summary.py RESULT.xml [RESULT.xml ...]
Exits 1 when a test failed or errored, or when no test ran at all.
"""
import sys
import xml.etree.ElementTree as ElementTree

passed = failed = skipped = 0
for path in dict.fromkeys(sys.argv[1:]):
    try:
        root = ElementTree.parse(path).getroot()
    except (OSError, ElementTree.ParseError) as error:
        print(f'cannot read {path}: {error}', file=sys.stderr)
        failed += 1
        continue
    suites = [root] if root.tag == 'testsuite' else root.iter('testsuite')
    for suite in suites:
        tests = int(suite.get('tests', 0))
        bad = int(suite.get('failures', 0)) + int(suite.get('errors', 0))
        skip = int(suite.get('skipped', 0))
        passed += tests - bad - skip
        failed += bad
        skipped += skip
print(f'total: {passed} passed, {failed} failed, {skipped} skipped')
sys.exit(1 if failed or not passed else 0)
