"""Sphinx configuration of the geardyn documentation site (``make docs``).

The user guide is the Markdown pages of this folder (MyST), the API reference is generated
from the ``__all__`` of geardyn and its public modules (see ``geardyn._api``), and the gallery
runs the scripts of ``examples/gallery`` and shows the figures they draw.
"""

from __future__ import annotations

import os
import types
from importlib import import_module
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")

HERE = Path(__file__).resolve().parent

from numpydoc.xref import DEFAULT_LINKS  # noqa: E402

import geardyn  # noqa: E402
from geardyn import _api  # noqa: E402

project = "geardyn"
author = "geardyn developers"
copyright = "geardyn developers"  # noqa: A001
release = version = geardyn.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "sphinx.ext.extlinks",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]

extlinks = {"doi": ("https://doi.org/%s", "doi:%s")}  # :doi:`10.1115/1.1758252` in references
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build"]
templates_path = ["_templates"]
nitpicky = True
# Types written in prose in docstrings ("array_like of float, shape (n,)") are not targets;
# numpydoc links only the geardyn names of numpydoc_xref_aliases below.
nitpick_ignore_regex = [(r"py:.*", r"(numpy|np|scipy|pandas|pd|xarray|xr|matplotlib|typer)\..*")]

# -- MyST: the Markdown pages are the source ------------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath", "deflist", "colon_fence"]
myst_heading_anchors = 3
suppress_warnings = ["myst.header"]  # pages that start at level 2 after a level-1 title

# -- autodoc / autosummary / numpydoc ---------------------------------------------------------
autosummary_generate = True
autosummary_imported_members = True
autodoc_typehints = "none"  # the types are in the numpydoc sections, linked by numpydoc
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = True
numpydoc_xref_ignore = "all"
numpydoc_attributes_as_param_list = True
# Every public name under its short name, so that "pair : GearPair" links to its page.
numpydoc_xref_aliases = {}
# numpydoc's default links (float, array_like, ...) point into the Python and NumPy sites through
# intersphinx, which would download their inventories at build time: shown as plain words here.
for _word in DEFAULT_LINKS:
    numpydoc_xref_aliases[_word] = _word
for _public in _api.public_names():
    numpydoc_xref_aliases.setdefault(_public.name, _public.fullname)
    numpydoc_xref_aliases[_public.fullname] = _public.fullname

# -- gallery: every examples/gallery/plot_*.py is run and its figures shown -------------------
sphinx_gallery_conf = {
    "examples_dirs": str(HERE.parent / "examples" / "gallery"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": True,
    "matplotlib_animations": False,
    "reset_modules": ("matplotlib",),
    "show_memory": False,
    "min_reported_time": 1,
    "write_computation_times": False,
    # "Examples using X" on each API page
    "doc_module": ("geardyn",),
    "backreferences_dir": "api/generated/backreferences",
}

# -- HTML -----------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = f"geardyn {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
}
html_static_path: list[str] = []
html_show_sourcelink = False


# -- the API reference pages, written from the public names at every build ----------------------
def _title(text: str, char: str = "=") -> str:
    return f"{text}\n{char * len(text)}\n"


def _write_if_changed(path: Path, text: str) -> None:
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


def write_api_pages(out: Path = HERE / "api") -> None:
    out.mkdir(exist_ok=True)
    names = _api.public_names()
    modules = _api.public_modules()
    index = [
        _title("API reference"),
        "Every public name of geardyn, generated from the ``__all__`` of the package and of "
        "its public modules. The names most used are also importable from ``geardyn`` "
        "itself (``geardyn.Gear`` is :class:`geardyn.geometry.Gear`).\n",
        ".. toctree::\n   :maxdepth: 1\n",
        *[f"   {m}" for m in modules],
        "",
    ]
    _write_if_changed(out / "index.rst", "\n".join(index) + "\n")
    for module_name in modules:
        module = import_module(module_name)
        lines = [_title(f"``{module_name}``"), f".. automodule:: {module_name}\n   :no-members:\n",
                 f".. currentmodule:: {module_name}\n"]
        own = [p for p in names if p.module == module_name]
        if own:
            lines.append(".. autosummary::\n   :toctree: generated/\n   :nosignatures:\n")
            lines += [f"   {p.name}" for p in own]
            lines.append("")
        elsewhere = []  # re-exports, documented on the page of the module that owns them
        for member in getattr(module, "__all__", ()):
            if member == "__version__" or any(p.module == module_name and p.name == member
                                              for p in own):
                continue
            value = getattr(module, member)
            if isinstance(value, types.ModuleType):
                elsewhere.append(f"- ``{member}``: the module :mod:`{value.__name__}`")
            else:
                target = _api.canonical(module_name, member)
                elsewhere.append(f"- ``{member}``: :obj:`{target}`")
        if elsewhere:
            lines.append(_title(f"Also importable from ``{module_name}``", "-"))
            lines += elsewhere
            lines.append("")
        _write_if_changed(out / f"{module_name}.rst", "\n".join(lines) + "\n")


write_api_pages()


# -- references to a public object under another of its names ----------------------------------
# ``geardyn.tooth_compliance`` (top-level), ``geardyn.stiffness.foundation.foundation_compliance``
# (the defining module) or a bare ``GearDesignError`` all point to the one page of the object.
_SHORT = {p.name: p.fullname for p in reversed(_api.public_names())}


def _public_target(target: str) -> str | None:
    target = target.lstrip("~.")
    if "." not in target:
        return _SHORT.get(target)
    module_name, _, name = target.rpartition(".")
    try:
        value = getattr(import_module(module_name), name)
    except (ImportError, AttributeError):
        return None
    for public in _api.public_names():
        if public.obj is value and public.name == name:
            return public.fullname
    return None


def _exists_in_geardyn(target: str) -> bool:
    """A real (if undocumented) module or object of geardyn, e.g. ``geardyn.stiffness.tvms``."""
    target = target.lstrip("~.")
    if not target.startswith("geardyn."):
        return False
    try:
        import_module(target)
        return True
    except ImportError:
        module_name, _, name = target.rpartition(".")
        try:
            return hasattr(import_module(module_name), name)
        except ImportError:
            return False


def _resolve_public(app, env, node, contnode):
    if node.get("refdomain") != "py":
        return None
    canonical_name = _public_target(node["reftarget"])
    if canonical_name is None or canonical_name == node["reftarget"]:
        # an internal module or helper that exists has no page: shown as code, not linked; a
        # name that does not exist at all stays a warning (a typo, or a renamed object)
        return contnode if _exists_in_geardyn(node["reftarget"]) else None
    domain = env.get_domain("py")
    return domain.resolve_xref(env, node["refdoc"], app.builder, "obj", canonical_name, node,
                               contnode)


def setup(app):
    app.connect("missing-reference", _resolve_public)
