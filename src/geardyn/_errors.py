"""The one exception type for bad input, and the warning category geardyn uses."""


class GearDesignError(ValueError):
    """Bad input: the message names the parameter, the allowed range and the value given.

    Every function and spec of geardyn raises it for a value it cannot use, before any work; it
    is a :class:`ValueError`, so code that already catches that keeps working. The command line
    prints its message on one line and exits with code 2.

    Examples
    --------
    >>> import geardyn
    >>> geardyn.Gear(teeth=3, module=2e-3, face_width=20e-3)
    Traceback (most recent call last):
    ...
    geardyn._errors.GearDesignError: teeth must be an integer in [5, 10000]; got 3
    >>> issubclass(geardyn.GearDesignError, ValueError)
    True
    """


class GearDesignWarning(UserWarning):
    """A design that is computed but deserves attention (undercut, fit range exceeded...).

    Examples
    --------
    A 12-tooth gear cut with the standard rack is undercut: geardyn computes the profile that is
    really generated and says so, once, with the shift that would avoid it.

    >>> import warnings
    >>> import geardyn
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     gear = geardyn.Gear(teeth=12, module=2e-3, face_width=20e-3)
    >>> gear.undercut, caught[0].category.__name__
    (True, 'GearDesignWarning')
    """
