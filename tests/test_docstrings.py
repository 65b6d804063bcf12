"""Every public name is documented as the API reference shows it, and its examples run.

Modelled on python-control's docstring test: for each public function and class (found from the
``__all__`` of geardyn and its public modules by :mod:`geardyn._api`, the same list the API
reference is generated from), and for each public method of those classes, the numpydoc sections
are parsed and compared with the signature:

- a summary line;
- every parameter of the signature documented (``Parameters``; for a frozen spec class,
  ``Attributes`` documents its fields), and nothing documented that the signature lacks;
- a ``Returns`` (or ``Yields``) section unless the function returns None;
- an ``Examples`` section, whose doctests are run by ``test_examples_run``.
"""

from __future__ import annotations

import doctest
import inspect
import warnings

import matplotlib
import pytest

matplotlib.use("Agg")

from numpydoc.docscrape import NumpyDocString  # noqa: E402

from geardyn import _api  # noqa: E402

PUBLIC = [p for p in _api.public_names() if inspect.isclass(p.obj) or callable(p.obj)]
IDS = [p.fullname for p in PUBLIC]

# Names whose docstrings were incomplete when this test was written (issue 16); each is expected
# to fail (test_pending_names_still_fail: once fixed, it leaves this list). New public names are
# never added here: document them. (Empty: every public name is documented.)
PENDING: frozenset[str] = frozenset()
DONE = [p for p in PUBLIC if p.fullname not in PENDING]


def _members(cls):
    """Public methods defined by geardyn on ``cls`` (properties have no parameters)."""
    for name, value in vars(cls).items():
        if name.startswith("_") or not inspect.isfunction(value):
            continue
        yield name, value


def _documented_names(section) -> set[str]:
    names = set()
    for param in section:
        for name in param.name.split(","):
            names.add(name.strip().lstrip("*"))
    return names


def _signature_names(obj, skip_first: bool) -> list[str]:
    try:
        signature = inspect.signature(obj)
    except (TypeError, ValueError):  # a builtin without a signature
        return []
    names = [p.name for p in signature.parameters.values()]
    if skip_first and names and names[0] in ("self", "cls"):
        names = names[1:]
    return names


def _problems(obj, *, is_class: bool = False, is_method: bool = False) -> list[str]:
    text = inspect.getdoc(obj)
    if not text:
        return ["no docstring"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # numpydoc warns on an unknown section: a mistake here
        try:
            doc = NumpyDocString(text)
        except (ValueError, UserWarning) as exc:
            return [f"docstring does not parse as numpydoc: {exc}"]
    out = []
    if not doc["Summary"]:
        out.append("no summary line")
    documented = _documented_names(doc["Parameters"]) | _documented_names(doc["Other Parameters"])
    if is_class:
        documented |= _documented_names(doc["Attributes"])
        target = obj.__init__ if "__init__" in vars(obj) or hasattr(obj, "__dataclass_fields__") \
            else None
        params = _signature_names(obj, skip_first=False) if target is not None else []
        if issubclass(obj, BaseException):
            params = []  # exceptions take their message
    else:
        params = _signature_names(obj, skip_first=is_method)
    missing = [p for p in params if p not in documented and not p.startswith("_")]
    if missing:
        out.append(f"parameters not documented: {missing}")
    if not is_class:
        unknown = sorted(_documented_names(doc["Parameters"]) - set(params))
        if unknown and params:
            out.append(f"documented but not in the signature: {unknown}")
        returns_none = inspect.signature(obj).return_annotation in (None, "None")
        if not returns_none and not (doc["Returns"] or doc["Yields"]):
            out.append("no Returns section")
    if not is_method and ">>>" not in "\n".join(doc["Examples"]):
        out.append("no Examples section with a doctest")
    return out


def _all_problems(public) -> list[str]:
    problems = _problems(public.obj, is_class=inspect.isclass(public.obj))
    if inspect.isclass(public.obj):
        for name, method in _members(public.obj):
            problems += [f"{name}: {p}" for p in _problems(method, is_method=True)]
    return problems


@pytest.mark.parametrize("public", DONE, ids=[p.fullname for p in DONE])
def test_public_name_is_documented(public):
    problems = _all_problems(public)
    assert not problems, (
        f"{public.fullname}: " + "; ".join(problems)
        + " (numpydoc sections: Parameters, Returns, Examples with a doctest; see docs/conf.py)")


def test_pending_names_still_fail():
    """The list of incomplete docstrings only shrinks: a name fixed must leave PENDING."""
    by_name = {p.fullname: p for p in PUBLIC}
    fixed = sorted(n for n in PENDING if n in by_name and not _all_problems(by_name[n]))
    assert not fixed, f"documented now, remove from PENDING: {fixed}"


def test_the_api_is_not_empty():
    # geardyn's public API had 142 names when this test was written; a discovery bug that
    # found none would make every other test here pass vacuously.
    assert len(PUBLIC) > 100


@pytest.mark.parametrize("public", PUBLIC, ids=IDS)
def test_examples_run(public, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # examples that write files write them here
    finder = doctest.DocTestFinder(recurse=True)
    tests = [t for t in finder.find(public.obj, public.fullname, globs={}) if t.examples]
    runner = doctest.DocTestRunner(
        optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    report: list[str] = []
    for test in tests:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # a documented warning is shown by its own example
            runner.run(test, out=report.append)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, "".join(report)
