"""The one exception type for bad input, and the warning category geardyn uses."""


class GearDesignError(ValueError):
    """Bad input: the message names the parameter, the allowed range and the value given."""


class GearDesignWarning(UserWarning):
    """A design that is computed but deserves attention (undercut, fit range exceeded...)."""
