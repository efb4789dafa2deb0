"""The documentation: every relative link and image resolves, and `make docs` builds the site."""

import glob
import os
import re
import subprocess

from conftest import REPO
import pytest

PAGES = [os.path.join(REPO, 'README.md')] + sorted(
    glob.glob(os.path.join(REPO, 'docs', '*.md')) +
    glob.glob(os.path.join(REPO, 'src', '*', 'README.md')))
LINK = re.compile(r'!?\[[^\]]*\]\(([^)\s]+)\)')
FENCE = re.compile(r'^(```|~~~)')


def prose(path):
    """Return the lines of a Markdown file outside code blocks."""
    lines, inside = [], False
    with open(path) as stream:
        for line in stream:
            if FENCE.match(line):
                inside = not inside
            elif not inside:
                lines.append(line)
    return lines


def slug(heading):
    """Return the anchor GitHub and MyST give a heading."""
    text = re.sub(r'[^\w\- ]', '', heading.strip().lower())
    return text.replace(' ', '-')


def anchors(path):
    return {slug(line.lstrip('#')) for line in prose(path) if re.match(r'^#{1,6} ', line)}


def relative_links(path):
    for line in prose(path):
        for target in LINK.findall(re.sub(r'`[^`]*`', '', line)):
            if not re.match(r'^[a-z]+://|^mailto:', target):
                yield target


@pytest.mark.parametrize('page', PAGES, ids=lambda p: os.path.relpath(p, REPO))
def test_every_relative_link_and_image_resolves(page):
    problems = []
    for target in relative_links(page):
        name, _, anchor = target.partition('#')
        resolved = os.path.normpath(os.path.join(os.path.dirname(page), name)) if name \
            else page
        if not os.path.exists(resolved):
            problems.append(f'{target}: no such file')
        elif anchor and resolved.endswith('.md') and anchor not in anchors(resolved):
            problems.append(f'{target}: no heading with that anchor')
    assert not problems, problems


def test_the_readme_is_a_front_door_that_links_every_page():
    with open(os.path.join(REPO, 'README.md')) as stream:
        text = stream.read()
    assert len(text.splitlines()) <= 200
    linked = {os.path.normpath(t.partition('#')[0]) for t in relative_links(
        os.path.join(REPO, 'README.md'))}
    # index.md and api.md are the site's own (its table of contents, the autodoc pages).
    pages = {os.path.relpath(p, REPO) for p in glob.glob(os.path.join(REPO, 'docs', '*.md'))
             if os.path.basename(p) not in ('index.md', 'api.md')}
    assert pages and pages <= linked, sorted(pages - linked)


def test_make_docs_builds_every_page_and_the_api_reference(tmp_path):
    out = tmp_path / 'html'
    result = subprocess.run(['make', '-s', 'docs', f'DOCS_OUT={out}'], cwd=REPO,
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr
    for page in glob.glob(os.path.join(REPO, 'docs', '*.md')):
        name = os.path.splitext(os.path.basename(page))[0]
        assert (out / f'{name}.html').stat().st_size > 2000, name
    api = (out / 'api.html').read_text()
    # The reference comes from the docstrings: a function of each package is there.
    for documented in ('fgnp_sim.world', 'fgnp_controller.genome', 'fgnp_evolver.fitness'):
        assert documented in api, documented
