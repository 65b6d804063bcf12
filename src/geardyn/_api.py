"""The public API, discovered from the ``__all__`` of geardyn and its public modules.

One definition for the API reference (``docs/conf.py``) and the docstring test
(``tests/test_docstrings.py``), so that a name added to an ``__all__`` anywhere is documented
and checked without a list to keep up to date.

The public modules are ``geardyn``, each of its packages and modules whose name does not start
with an underscore and that declare ``__all__`` (except the command line, documented in the user
guide), and every module that one of those lists in its ``__all__`` (``geardyn.stiffness.iso6336``).
An object is documented once, under the most specific public module that lists it.
"""

from __future__ import annotations

import pkgutil
import types
from dataclasses import dataclass
from importlib import import_module

ROOT = "geardyn"
EXCLUDED = frozenset({"geardyn.cli"})  # the command line has its own page (docs/cli.md)


@dataclass(frozen=True)
class PublicName:
    """One public object: the module that documents it, its name, and the object."""

    module: str
    name: str
    obj: object

    @property
    def fullname(self) -> str:
        return f"{self.module}.{self.name}"


def public_modules() -> list[str]:
    """Names of the public modules, ``geardyn`` first, then sorted."""
    root = import_module(ROOT)
    found = {ROOT}
    for info in pkgutil.iter_modules(root.__path__, prefix=f"{ROOT}."):
        short = info.name.rsplit(".", 1)[-1]
        if short.startswith("_") or info.name in EXCLUDED:
            continue
        if hasattr(import_module(info.name), "__all__"):
            found.add(info.name)
    for name in sorted(found):  # modules listed in a public __all__ (geardyn.stiffness.iso6336)
        module = import_module(name)
        for member in getattr(module, "__all__", ()):
            value = getattr(module, member, None)
            if isinstance(value, types.ModuleType) and value.__name__.startswith(f"{ROOT}."):
                if value.__name__ not in EXCLUDED:
                    found.add(value.__name__)
    return sorted(found, key=lambda n: (n != ROOT, n))


def _exports(module_name: str) -> list[str]:
    module = import_module(module_name)
    return [n for n in getattr(module, "__all__", ()) if n != "__version__"]


def public_names() -> list[PublicName]:
    """Every public non-module object, each once, under the most specific module listing it."""
    modules = public_modules()
    owner: dict[tuple[str, int], PublicName] = {}
    for module_name in modules:
        module = import_module(module_name)
        for name in _exports(module_name):
            value = getattr(module, name)
            if isinstance(value, types.ModuleType):
                continue
            key = (name, id(value))  # a re-export is the same object under the same name
            current = owner.get(key)
            depth = module_name.count(".")
            if current is None or depth > current.module.count("."):
                owner[key] = PublicName(module_name, name, value)
    return sorted(owner.values(), key=lambda p: (p.module, p.name))


def canonical(module_name: str, name: str) -> str:
    """The full name under which ``module_name.name`` is documented."""
    module = import_module(module_name)
    value = getattr(module, name)
    if isinstance(value, types.ModuleType):
        return value.__name__
    for public in public_names():
        if public.obj is value and public.name == name:
            return public.fullname
    return f"{module_name}.{name}"
