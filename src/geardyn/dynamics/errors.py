r"""Gear errors: runout and eccentricity of each gear, and tooth pitch deviations.

A real healthy pair is not perfect: each gear's teeth are not exactly equally spaced (a gear cut
or ground off-centre carries a once-per-revolution pattern in its tooth positions, its runout)
and each gear may run eccentric on its shaft. These are *kinematic* errors: with no load, the
gear lags (or leads) the position of perfect conjugate action by a no-load transmission error
delta. They are the source of the first-order shaft sidebands of a healthy rig (measured 5-27 dB
below the mesh line, ``docs/measurement.md``), which a perfect pair does not have.

They enter the dynamics as a displacement excitation, through the contact law of the extended
model (``GearSystem(contact="extended")``): pair k carries

.. math:: f_k = K_k(s) \max(0,\ y - e(s) - \delta_k(\theta))

with e(s) its geometric no-load gap (``geardyn.geometry.contact.no_load_gap``) and

.. math:: \delta_k(\theta) = f_{p, k \bmod z_p} + f_{g, k \bmod z_g}
          + E_p \sin(\theta + \psi_p) + E_g \sin(\theta z_p / z_g + \psi_g)

at pinion angle theta (gear angle theta z_p / z_g). A positive delta opens the pair's gap: the
tooth flank lies behind its nominal position (material missing) and the gear lags.

- Tooth position deviations f_i (per tooth, constant while that tooth is in mesh): the given
  ``*_pitch`` values plus the runout pattern R sin(2 pi i / z + phi) (tooth i enters the mesh at
  gear angle 2 pi i / z). ISO 1328-1 calls the deviation along the pitch circle the cumulative
  pitch deviation; the single pitch deviations are its differences f_i - f_{i-1}. At each tooth
  change delta steps, so these errors excite the mesh frequency's sidebands: a runout R gives
  the excitation lines R / z at f_m +- f_shaft (a staircase of a sinusoid, ``docs/measurement.md``).
- Eccentricity E (a gear mounted off-centre): the whole flank moves along the line of action by
  E sin(angle + psi) continuously (the centre offset's component along the line of action;
  Velex & Maatar 1996). Every pair in contact sees the same term, so the loaded transmission
  error is the perfect pair's plus this term exactly; in a speed-held pair the rigid relative
  rotation absorbs it with a force m_e omega^2 E only, so it makes a once-per-revolution
  transmission error but almost no sidebands (``tests/dynamics/test_errors.py``). The change of
  the centre distance it also makes (second order: pressure angle, contact ratio) is left out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from geardyn._errors import GearDesignError
from geardyn._validate import require_in_range, require_real

__all__ = ["MAX_ERROR", "GearErrors"]

MAX_ERROR = 50e-6
"""Largest runout amplitude and pitch deviation accepted [m]. The extension zones of the corner
contact reach no-load gaps of 200 um (``DEFAULT_GAP_LIMIT``); errors of this size keep the
engagement of every pair well inside them."""


def _pitch(name: str, values) -> tuple[float, ...]:
    if values is None:
        return ()
    if isinstance(values, np.ndarray):
        values = values.tolist()
    if not isinstance(values, (list, tuple)):
        raise GearDesignError(f"{name} must be a sequence of one deviation per tooth [m] (or "
                              f"empty); got {values!r}")
    return tuple(require_in_range(f"{name}[{i}]", v, -MAX_ERROR, MAX_ERROR)
                 for i, v in enumerate(values))


_SCALARS = ("runout", "eccentricity")


@dataclass(frozen=True)
class GearErrors:
    """Runout, eccentricity and pitch errors of the pinion and the gear (all zero by default).

    Parameters
    ----------
    pinion_runout, gear_runout : float
        Amplitude R of the once-per-revolution pattern of tooth position deviations
        f_i = R sin(2 pi i / z + phase) [m], in [0, 50e-6] (a gear cut off-centre).
    pinion_runout_phase_deg, gear_runout_phase_deg : float
        Its phase [deg].
    pinion_eccentricity, gear_eccentricity : float
        Amplitude E of the continuous once-per-revolution transmission error of a gear mounted
        off-centre, E sin(angle + phase) [m], in [0, 50e-6].
    pinion_eccentricity_phase_deg, gear_eccentricity_phase_deg : float
        Its phase at gear angle 0 (pinion angle 0: pinion tooth 0 enters the mesh) [deg].
    pinion_pitch, gear_pitch : sequence of float
        Further position deviation of each tooth's drive flank along the line of action [m],
        one per tooth (tooth 0 first, in the order the teeth enter the mesh), each in
        [-50e-6, 50e-6]; empty (default) for none. Positive: behind its nominal position.

    Notes
    -----
    The transmission error they make is :meth:`transmission_error`; the dynamics apply it
    through each pair's no-load gap (module docstring). ``GearSystem`` checks the pitch lengths
    against the tooth counts.

    Examples
    --------
    >>> import geardyn
    >>> errors = geardyn.GearErrors(pinion_runout=2e-6, gear_eccentricity=5e-6)
    >>> pair = geardyn.reference_system().pair
    >>> errors.period_revolutions(pair)     # the gear carries an error: the hunting period
    84
    >>> float(errors.tooth_deviation("pinion", 23)[0])   # R sin(0)
    0.0
    >>> system = geardyn.reference_system(errors=errors)  # then simulate(system, ...)
    """

    pinion_runout: float = 0.0
    pinion_runout_phase_deg: float = 0.0
    gear_runout: float = 0.0
    gear_runout_phase_deg: float = 0.0
    pinion_eccentricity: float = 0.0
    pinion_eccentricity_phase_deg: float = 0.0
    gear_eccentricity: float = 0.0
    gear_eccentricity_phase_deg: float = 0.0
    pinion_pitch: tuple = ()
    gear_pitch: tuple = ()

    def __post_init__(self):
        set_ = object.__setattr__
        for side in ("pinion", "gear"):
            for kind in _SCALARS:
                name = f"{side}_{kind}"
                set_(self, name, require_in_range(name, getattr(self, name), 0.0, MAX_ERROR))
                phase = f"{name}_phase_deg"
                set_(self, phase, require_real(phase, getattr(self, phase)))
            set_(self, f"{side}_pitch", _pitch(f"{side}_pitch", getattr(self, f"{side}_pitch")))

    def _side_zero(self, side: str) -> bool:
        return (getattr(self, f"{side}_runout") == 0.0
                and getattr(self, f"{side}_eccentricity") == 0.0
                and not any(getattr(self, f"{side}_pitch")))

    @property
    def is_zero(self) -> bool:
        """True when no error is set (the perfect pair)."""
        return self._side_zero("pinion") and self._side_zero("gear")

    @property
    def on_gear(self) -> bool:
        """True when an error repeats with the gear's revolution (not the pinion's)."""
        return not self._side_zero("gear")

    def check(self, pair) -> None:
        """Raise ``GearDesignError`` unless each pitch sequence has one value per tooth.

        Parameters
        ----------
        pair : GearPair
            The pair whose tooth counts the sequences must match.
        """
        for side in ("pinion", "gear"):
            values = getattr(self, f"{side}_pitch")
            teeth = getattr(pair, side).teeth
            if values and len(values) != teeth:
                raise GearDesignError(f"errors.{side}_pitch must hold one deviation per tooth "
                                      f"({teeth}) or none; got {len(values)}")

    def period_revolutions(self, pair) -> int:
        """Pinion revolutions after which the errors repeat.

        Parameters
        ----------
        pair : GearPair

        Returns
        -------
        int
            1, or the hunting period z_g / gcd(z_p, z_g) when the gear carries an error.
        """
        if not self.on_gear:
            return 1
        z_p, z_g = pair.pinion.teeth, pair.gear.teeth
        return z_g // math.gcd(z_p, z_g)

    def tooth_deviation(self, side: str, teeth: int) -> np.ndarray:
        """Position deviation f_i of each tooth of one gear [m].

        Parameters
        ----------
        side : {"pinion", "gear"}
        teeth : int
            Its tooth count z.

        Returns
        -------
        ndarray, shape (teeth,)
            The pitch values plus the runout pattern R sin(2 pi i / z + phase).
        """
        i = np.arange(teeth)
        runout = getattr(self, f"{side}_runout")
        phase = math.radians(getattr(self, f"{side}_runout_phase_deg"))
        f = runout * np.sin(2.0 * math.pi * i / teeth + phase)
        pitch = getattr(self, f"{side}_pitch")
        return f + np.asarray(pitch) if pitch else f

    def transmission_error(self, pair, pinion_angle, pair_index=None) -> np.ndarray:
        r"""No-load transmission error delta [m] at pinion angles (and for pairs k).

        Parameters
        ----------
        pair : GearPair
        pinion_angle : array_like
            theta [rad].
        pair_index : array_like of int, optional
            Order of entry k of the pair (pinion tooth k mod z_p, gear tooth k mod z_g),
            broadcast with ``pinion_angle``; None: the eccentricity terms only (shared by all
            pairs).

        Returns
        -------
        ndarray
            delta_k(theta) [m] (module docstring), broadcast shape.
        """
        theta = np.asarray(pinion_angle, dtype=float)
        z_p, z_g = pair.pinion.teeth, pair.gear.teeth
        delta = (self.pinion_eccentricity
                 * np.sin(theta + math.radians(self.pinion_eccentricity_phase_deg))
                 + self.gear_eccentricity
                 * np.sin(theta * (z_p / z_g) + math.radians(self.gear_eccentricity_phase_deg)))
        if pair_index is None:
            return delta
        k = np.asarray(pair_index, dtype=np.int64)
        teeth = (self.tooth_deviation("pinion", z_p)[k % z_p]
                 + self.tooth_deviation("gear", z_g)[k % z_g])
        return delta + teeth
