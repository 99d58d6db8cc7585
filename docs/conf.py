"""Sphinx configuration of the qiskit_astar documentation (``make docs``)."""

from __future__ import annotations

import contextlib
import logging
from pathlib import Path

from qiskit_astar import __version__

with contextlib.suppress(ImportError):  # accessible-pygments, a style plugin Pygments loads
    import a11y_pygments  # noqa: F401 - its import calls logging.basicConfig(level=INFO)
logging.getLogger().setLevel(logging.WARNING)  # so Qiskit's and reno's INFO records stay quiet

project = "qiskit_astar"
author = "The qiskit_astar developers"
copyright = "2026, The qiskit_astar developers"  # noqa: A001 - Sphinx's name
release = __version__
version = ".".join(__version__.split(".")[:2])

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "myst_nb",
    "reno.sphinxext",
]

html_theme = "qiskit-ecosystem"
html_title = f"{project} {release}"

# Results stay in docs/results (written by `qiskit-astar reproduce --out docs/results`) and are
# included by reproducing.md, not rendered as pages of their own.
exclude_patterns = [
    "_build",
    "reference",  # the committed references, included by cli.md and parameters.md
    "results/*.md",
    "results/*/*.md",
    "tutorials/.ipynb_checkpoints",
    "tutorials/data",  # the examples' input files, not pages
]


source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}

# The notebooks are executed by `make test` (nbmake) and stored with their outputs; the docs
# build renders those outputs and never runs a cell.
nb_execution_mode = "off"
myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3

autosummary_generate = True
templates_path = ["_templates"]
autodoc_typehints = "description"
autodoc_member_order = "bysource"
napoleon_google_docstring = True
napoleon_numpy_docstring = False
