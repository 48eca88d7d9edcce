"""Sphinx configuration of the slingstab documentation.

Built offline: no intersphinx inventories, no MathJax (equations are written in Unicode), the
theme's assets are bundled.  Build: ``python -m sphinx -W --keep-going -b html docs docs/_build/html``.
"""
import os
import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE / "_ext"))
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # small matrices: a threaded BLAS only costs time
os.environ.setdefault("SLINGSTAB_JOBS", "1")  # gallery scripts draw in-process

import slingstab  # noqa: E402

project = "slingstab"
author = "the slingstab developers"
copyright = "the slingstab developers, MIT licence"
release = version = slingstab.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
    "cliref",
    "configref",
]

smartquotes = False  # option names keep their two hyphens (--fail-if-unstable)
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "**.ipynb_checkpoints", "auto_examples/*.py", "auto_examples/*.ipynb",
                    "auto_examples/*.zip", "auto_examples/*.json", "auto_examples/*.md5"]
myst_enable_extensions = ["colon_fence", "deflist"]
myst_heading_anchors = 3

autosummary_generate = True
autodoc_default_options = {"members": True}
autodoc_typehints = "none"  # numpydoc's Parameters sections carry the types and units
numpydoc_show_class_members = False
numpydoc_validation_checks = set()

sphinx_gallery_conf = {
    "examples_dirs": str(HERE.parent / "examples"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "matplotlib_animations": False,
    "image_scrapers": ("figscraper.scrape",),
    "reset_modules": ("matplotlib",),
    "show_memory": False,
    "plot_gallery": "True",
    "abort_on_example_error": True,
    "only_warn_on_example_error": False,
}

html_theme = "pydata_sphinx_theme"
html_title = f"slingstab {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version"],
}
html_static_path = ["_static"]
html_favicon = "_static/favicon.svg"  # without one, browsers ask for /favicon.ico and log a 404
html_show_sourcelink = False
html_last_updated_fmt = None
# the theme's colour mode; left empty, its script logs "invalid theme mode" as a console error
html_context = {"default_mode": "auto"}
