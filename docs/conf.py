"""Sphinx configuration of the ancf_fem documentation (``python -m sphinx -W -b html docs docs/_build``)."""

import os
import sys
from importlib.metadata import version as installed_version

sys.path.insert(0, os.path.abspath(os.path.join(os.path.dirname(__file__), "_ext")))
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # the gallery's timings, as the report's

project = "ancf_fem"
author = "the ancf_fem developers"
copyright = "2026, the ancf_fem developers"
release = installed_version("ancf_fem")
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
    "myst_parser",  # the how-to pages, the report and the code map are Markdown
    "validation_tables",  # docs/_ext: the validation page's tables from the recorded CSVs
]

myst_heading_anchors = 3
autosummary_generate = True
autodoc_default_options = {"members": True, "inherited-members": False}
numpydoc_show_class_members = False  # autosummary lists the members once
numpydoc_class_members_toctree = False
default_role = "code"  # `x` in a docstring is code, as in the README

sphinx_gallery_conf = {
    "examples_dirs": ["../examples/tutorial"],
    "gallery_dirs": ["tutorial"],
    "filename_pattern": r"/plot_",  # every tutorial step runs when the docs are built
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "remove_config_comments": True,
}

html_theme = "pydata_sphinx_theme"
html_title = f"ancf_fem {release}"
html_theme_options = {"navigation_with_keys": False, "show_toc_level": 2}
html_static_path = []
exclude_patterns = ["_build", "_generated", "validation", "**.ipynb_checkpoints"]


def escape_bars(app, what, name, obj, options, lines):
    """The docstrings write norms as plain text, |r'|: escape the bars that RST reads as
    substitutions, except in literal blocks (after a line ending in ``::``)."""
    literal_indent = None  # the indentation of the line that opened a literal block
    for k, line in enumerate(lines):
        indent = len(line) - len(line.lstrip())
        if literal_indent is not None and line.strip() and indent <= literal_indent:
            literal_indent = None
        if literal_indent is None:
            lines[k] = line.replace("|", "\\|")
            if line.rstrip().endswith("::"):
                literal_indent = indent


def setup(app):
    app.connect("autodoc-process-docstring", escape_bars)
