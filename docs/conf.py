"""Sphinx configuration of the ctrt-sim documentation (``make docs``).

Pages are Markdown (myst-parser); the API reference is autodoc + autosummary with numpydoc
docstrings; the Python examples are a sphinx-gallery; the scene gallery, the key tables and
the command-line reference are generated from the code by ``_ext/ctrt_docs.py`` at every
build, so none of them can go stale.
"""

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

import ctrt_sim  # noqa: E402

project = "ctrt-sim"
author = "the ctrt-sim authors"
copyright = "the ctrt-sim authors, MIT licence"
release = version = ctrt_sim.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.intersphinx",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
    "ctrt_docs",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = [
    "_build",
    "_generated",
    "examples/README.txt",
    "sg_execution_times.rst",
]
myst_enable_extensions = ["colon_fence", "deflist"]  # no math: MathJax needs the network
myst_heading_anchors = 3

# offline: intersphinx would fetch inventories from the network; no mappings are used
intersphinx_mapping = {}

autosummary_generate = True
autodoc_default_options = {"members": True, "inherited-members": False}
autodoc_typehints = "none"  # numpydoc's Parameters sections give the types
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = True
# words numpydoc type fields use that are not classes: kept as plain text
numpydoc_xref_ignore = {
    "or",
    "of",
    "to",
    "optional",
    "default",
    "array",
    "array-like",
    "ndarray",
    "callable",
    "float",
    "int",
    "str",
    "bool",
    "dict",
    "list",
    "tuple",
    "None",
    "Path",
    "path",
    "sequence",
    "iterable",
    "mapping",
    "object",
    "scalar",
    "arrays",
    "floats",
    "bytes",
    "type",
    "class",
    "subclass",
    "function",
    "shape",
    "same",
    "as",
    "any",
    "numbers",
}
numpydoc_xref_aliases = {
    "bool": ":class:`python:bool`",  # numpydoc's default is a label in Python's inventory
    "Equilibrium": "ctrt_sim.Equilibrium",
    "Profile": "ctrt_sim.Profile",
    "Material": "ctrt_sim.Material",
    "Scene": "ctrt_sim.Scene",
    "Result": "ctrt_sim.Result",
    "Event": "ctrt_sim.Event",
    "Parameter": "ctrt_sim.Parameter",
}
nitpicky = True
# Names the reference cannot link without the network (Python's and numpy's own
# objects: intersphinx is off for an offline build) and the package's private helpers
# that public signatures mention. Everything else must resolve.
nitpick_ignore_regex = [
    (r"py:.*", r"python:.*"),  # numpydoc links builtins into Python's inventory: offline
    (r"term", r"numpy:.*"),  # "array_like" links into numpy's glossary: offline
    (r"py:.*", r"(numpy|np|matplotlib|pathlib|os|collections|typing|enum|argparse)\..*"),
    (r"py:.*", r"ctrt_sim\.(model|sim|output|sweep|figures|bench)\._.*"),
    (r"py:class", r"(Path|Figure|ndarray|datetime|Enum|StrEnum|Callable|Iterable|Mapping)"),
    (r"py:class", r"(float|int|str|bool|dict|list|tuple|None|type|object|bytes)"),
    (r"py:mod", r"ctrt_sim\..*"),  # the reference documents names, not module pages
    (r"py:meth", r"(W|derivs|psi|psi_derivs)"),  # what a material subclass writes itself
]

html_theme = "pydata_sphinx_theme"
html_title = f"ctrt-sim {release}"
templates_path = ["_templates"]
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": [],
}
html_sidebars = {"**": ["sidebar-nav-bs"]}
html_show_sourcelink = False

sphinx_gallery_conf = {
    "examples_dirs": "examples",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "min_reported_time": 1e9,  # no timings on the pages: two builds give the same pages
    "show_memory": False,
    "show_signature": False,
    "reset_modules": ("matplotlib",),
}
