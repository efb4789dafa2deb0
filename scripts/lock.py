"""
Write requirements.txt: every distribution pip installed in a venv, pinned.

Usage: python scripts/lock.py < pip-inspect.json > requirements.txt
Distributions without pip's RECORD (egg-info that the ROS wheels ship inside themselves) are
not separate PyPI projects and are left out.
"""
import json
import sys

report = json.load(sys.stdin)
print('# Pinned from requirements.in by `make lock`; do not edit by hand.')
for dist in sorted(report['installed'], key=lambda d: d['metadata']['name'].lower()):
    name = dist['metadata']['name']
    if dist.get('installer') != 'pip' or name.lower() in ('pip', 'setuptools', 'wheel'):
        continue
    print(f"{name}=={dist['metadata']['version']}")
