"""The public names of ``geardyn`` resolve to what the contracts of docs/architecture.md say."""

import inspect
import types

import pytest

import geardyn
from geardyn import _validate
from geardyn._errors import GearDesignError


@pytest.mark.parametrize("name", sorted(set(geardyn.__all__) - {"__version__"}))
def test_every_public_name_resolves(name):
    value = getattr(geardyn, name)
    if name in geardyn._MODULES:
        assert isinstance(value, types.ModuleType)
    else:  # functions and classes, never a module that shadows its namesake function
        assert inspect.isclass(value) or inspect.isfunction(value) or name == "STEEL"


def test_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'nonexistent'"):
        geardyn.nonexistent  # noqa: B018


def test_validation_messages_name_parameter_range_and_value():
    with pytest.raises(GearDesignError, match=r"poisson_ratio must be in \[0, 0.5\); got 0.7"):
        _validate.require_in_range("poisson_ratio", 0.7, 0.0, 0.5, high_open=True)
    with pytest.raises(GearDesignError, match=r"teeth must be an integer in \[5, inf\]; got 3"):
        _validate.require_int("teeth", 3, low=5)
    with pytest.raises(GearDesignError, match=r"root must be one of .*did you mean 'trochoid'"):
        _validate.require_choice("root", "trochiod", ("trochoid", "simplified"))
    with pytest.raises(GearDesignError, match=r"signal must be finite everywhere; got nan at flat"):
        _validate.require_finite_array("signal", [1.0, float("nan")])
