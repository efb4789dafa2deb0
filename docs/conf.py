"""Sphinx configuration of the FGNP documentation (`make docs`): MyST pages and the API."""

project = 'FGNP'
author = 'FGNP developers'
extensions = ['myst_parser', 'sphinx.ext.autodoc']
source_suffix = {'.md': 'markdown'}
root_doc = 'index'
# Headings up to level 4 get the anchors GitHub gives them, so links work in both places.
myst_heading_anchors = 4
myst_enable_extensions = ['colon_fence']
exclude_patterns = ['_build', 'images/*.dot']
html_theme = 'alabaster'
html_title = 'FGNP'
autodoc_member_order = 'bysource'
autodoc_default_options = {'members': True, 'undoc-members': False}
# Pages link to files of the repository outside docs/ (results, configs): not documents.
suppress_warnings = ['myst.xref_missing']


def _plain_docstring(app, what, name, obj, options, lines):
    # The docstrings are plain text in the ROS 2 Python style (pep257), not reStructuredText:
    # shown as written, they never trip the RST parser.
    if lines:
        lines[:] = ['::', ''] + ['    ' + line for line in lines] + ['']


def setup(app):
    """Register the docstring filter."""
    app.connect('autodoc-process-docstring', _plain_docstring)
