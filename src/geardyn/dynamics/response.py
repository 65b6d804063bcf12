"""The result of a simulation: ``Response`` (time on the last axis) and its lazily filtered
state channels."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from geardyn._errors import GearDesignError
from geardyn._schema import DEFAULT_SENSOR_LOCATION, SENSOR_LOCATIONS, SENSOR_QUANTITIES
from geardyn._validate import require_choice, require_in_range
from geardyn.dynamics._filters import bearing_force_decimate, fir_decimate
from geardyn.dynamics.housing import housing_acceleration
from geardyn.dynamics.model import DOF_NAMES, DOF_UNITS, GearSystem

if TYPE_CHECKING:
    from geardyn.dynamics.steady_state import SteadyChannels

__all__ = ["Response"]


class _Channels:
    """The stored run at ``oversample * fs``, filtered and decimated row by row on demand.

    The DAQ filter costs about as much as the integration when all 18 rows (6 DOF x
    displacement, velocity, acceleration) are filtered, while a dataset sample needs only the
    two rows of one sensor signal. Each row is filtered the first time it is read (the same
    arithmetic as filtering them all: ``fir_decimate`` treats rows independently), then kept;
    a whole block (``Response.acceleration``) is filtered into its own array.
    """

    QUANTITIES = ("displacement", "velocity", "acceleration")

    def __init__(self, plan, q, v, a, force, loss):
        self._raw = dict(zip(self.QUANTITIES, (q, v, a), strict=True))
        self._force = force
        self._loss = loss
        self._fir = plan.fir
        self._step = plan.oversample
        self._n_out = plan.n_out
        self._rows: dict = {}

    def point_samples(self) -> tuple[np.ndarray, np.ndarray]:
        """The mesh force and the contact flag at the output samples, (n_out,) each."""
        step, n_out = self._step, self._n_out
        half = 0 if self._fir is None else self._fir.size // 2
        # the samples at the filter's centres half + step j (strided slices, not index arrays)
        force = self._force[half::step][:n_out].copy()
        # lost at some evaluation of the stored samples (centre - step, centre]: OR of `step`
        # flags (a cumulative sum over all stored samples cost ~1 ms per signal-second)
        loss = self._loss[half::step][:n_out].copy()
        for back in range(1, step):
            first = 0 if half >= back else 1  # the first centre has no sample `back` before it
            start = half - back + first * step
            loss[first:] |= self._loss[start::step][:n_out - first]
        return force, loss

    def row(self, quantity: str, dof: int) -> np.ndarray:
        """One DOF's filtered record (n_out,)."""
        key = (quantity, dof)
        if key not in self._rows:
            raw = self._raw[quantity][dof:dof + 1]
            if self._fir is None:
                out = raw[0]
            else:
                out = fir_decimate(raw, self._fir, self._step, np.empty((1, self._n_out)))[0]
            self._rows[key] = out
        return self._rows[key]

    def bearing_force(self, system: GearSystem) -> np.ndarray:
        """The filtered bearing forces (2, n_out) on the housing, x and y [N] (kept).

        The filter is linear, so the force k_b u + c_b u' is formed at the stored rate and
        filtered once per direction, instead of filtering the eight state rows it uses. The
        same arithmetic as ``housing.bearing_force`` of the stored rows, then ``fir_decimate``.
        """
        if "bearing_force" not in self._rows:
            self._rows["bearing_force"] = self._bearing_force(system, None)
        return self._rows["bearing_force"]

    def projected_bearing_force(self, system: GearSystem, w_x: float, w_y: float) -> np.ndarray:
        """The filtered w_x F_x + w_y F_y (n_out,) [N]: one filtered row for a sensor direction,
        equal to projecting ``bearing_force`` to round-off (filter and projection commute)."""
        return self._bearing_force(system, np.array([[w_x, w_y]]))[0]

    def _bearing_force(self, system, projection):
        """Rows ``projection`` (m, 2) of the filtered force (None: both directions, as is)."""
        q, v = self._raw["displacement"], self._raw["velocity"]
        if self._fir is None:
            from geardyn.dynamics.housing import bearing_force

            force = bearing_force(system, q, v)
            return force if projection is None else projection @ force
        # formed while splitting the record into its polyphase components: no (2, n_stored)
        # temporaries (``_filters.bearing_force_decimate``); the identity gives F_x, F_y as is
        projection = np.eye(2) if projection is None else projection
        return bearing_force_decimate(
            q, v, np.array(system.bearing_stiffness, dtype=float),
            np.array(system.bearing_damping, dtype=float), projection, self._fir, self._step,
            np.empty((projection.shape[0], self._n_out)))

    def block(self, quantity: str) -> np.ndarray:
        """All six DOF (6, n_out), a new array: the rows kept are copied in, the others are
        filtered straight into it and not kept (a kept row must not alias the caller's array,
        and keeping both would double the memory of a record read whole: fresh memory costs
        about as much as the filter here)."""
        raw = self._raw[quantity]
        if self._fir is None:
            return np.array(raw)
        out = np.empty((6, self._n_out))
        for dof in range(6):
            kept = self._rows.get((quantity, dof))
            if kept is None:
                fir_decimate(raw[dof:dof + 1], self._fir, self._step, out[dof:dof + 1])
            else:
                out[dof] = kept
        return out


@dataclass(frozen=True)
class Response:
    """The simulated vibration, sampled at ``fs``; time on the last axis.

    Attributes
    ----------
    time : ndarray (n,)
        Time from the start of the record [s] (the record starts ``start_time`` after t = 0).
    displacement, velocity, acceleration : ndarray (6, n)
        Per DOF in the order ``DOF_NAMES`` [m, m/s, m/s^2; rad, rad/s, rad/s^2]; anti-alias
        filtered on first access (``signal`` filters only the two rows it projects).
    mesh_force : ndarray (n,)
        Normal mesh force F [N], point samples (never filtered, so never tensile); taken on
        first access, with ``contact_loss``.
    transmission_error : ndarray (n,)
        Dynamic transmission error y = y_p - y_g + R_p theta_p - R_g theta_g [m]: the mesh
        compression along the line of action.
    contact_loss : ndarray (n,) bool
        True when no mesh force was transmitted (flanks separated, or a zero-stiffness zone) at
        some time in the sampling interval ending here.
    fs : float
        Sampling rate [Hz].
    system : GearSystem
    faults : tuple
    start_time : float
        Integration time of the first sample [s] (settling time).
    time_step : float
        Integration step used [s].
    pinion_angle : ndarray (n,)
        Pinion angle at each sample [rad]: omega_p (start_time + time) at constant speed, the
        integrated shaft angle with a ``speed_ratio`` (0 mod 2 pi at the start when the settle is
        whole turns); the angle the mesh table was read at, so a tacho can be derived from it.
    steady_state_period : float or None
        The period P [s] of the periodic steady state the record was read from after two
        integrated periods agreed (``simulate(periodic=True)``), or None when the whole record
        was integrated.

    Examples
    --------
    >>> import geardyn
    >>> response = geardyn.simulate(geardyn.reference_system(), duration=0.02)
    >>> response.displacement.shape   # the 6 DOF over time
    (6, 1024)
    >>> response.signal(location="housing").shape
    (1024,)
    >>> sorted(response.to_xarray().data_vars)[:2]
    ['acceleration', 'contact_loss']
    """

    time: np.ndarray
    fs: float
    system: GearSystem
    faults: tuple
    start_time: float
    time_step: float
    pinion_angle: np.ndarray
    _channels: _Channels | SteadyChannels = field(repr=False, compare=False)
    steady_state_period: float | None = None

    # The state is filtered on first access (``_Channels``): a caller that reads one sensor
    # signal pays for two filtered rows, not eighteen (nor the point samples).
    @cached_property
    def _point_samples(self) -> tuple[np.ndarray, np.ndarray]:
        return self._channels.point_samples()

    @cached_property
    def mesh_force(self) -> np.ndarray:
        return self._point_samples[0]

    @cached_property
    def contact_loss(self) -> np.ndarray:
        return self._point_samples[1]

    @cached_property
    def displacement(self) -> np.ndarray:
        return self._channels.block("displacement")

    @cached_property
    def velocity(self) -> np.ndarray:
        return self._channels.block("velocity")

    @cached_property
    def acceleration(self) -> np.ndarray:
        return self._channels.block("acceleration")

    @cached_property
    def transmission_error(self) -> np.ndarray:
        row = self._channels.row
        r_p, r_g = self.system.pinion_base_radius, self.system.gear_base_radius
        return (row("displacement", 1) - row("displacement", 4)
                + r_p * row("displacement", 2) - r_g * row("displacement", 5))

    def signal(self, direction_deg: float | None = None,
               location: str = DEFAULT_SENSOR_LOCATION,
               quantity: str = "acceleration") -> np.ndarray:
        """The sensor signal: a bearing's or the housing's motion projected on one direction of
        the x-y plane.

        Parameters
        ----------
        direction_deg : float, optional
            Direction of the sensor axis from the x axis (friction direction) towards the y axis
            (line of action) [deg]. Default 90: along the line of action, the radial direction
            in which the mesh force loads the bearing.
        location : {"housing", "pinion", "gear"}
            The housing (default: ``geardyn._schema.DEFAULT_SENSOR_LOCATION``, as configs,
            datasets and the seed; ``housing_acceleration``: needs ``system.housing``;
            acceleration only), or a bearing (the gear body on it).
        quantity : {"acceleration", "velocity", "displacement"}
            [m/s^2, m/s, m].

        Returns
        -------
        ndarray (n,)
        """
        location = require_choice("location", location, SENSOR_LOCATIONS)
        quantity = require_choice("quantity", quantity, SENSOR_QUANTITIES)
        # the config's range: one turn either way (1e300 deg would be a direction of round-off)
        angle = math.radians(90.0 if direction_deg is None else
                             require_in_range("direction_deg", direction_deg, -360.0, 360.0))
        if location == "housing":
            if quantity != "acceleration":
                raise GearDesignError(f"quantity must be 'acceleration' for location 'housing' "
                                      f"(an accelerometer on the housing); got {quantity!r}")
            # project the force, then one filtered row and one FFT pair (not two): linear
            # operations commute, the same signal as projecting housing_acceleration()
            system = self._housed()
            force = self._channels.projected_bearing_force(system, math.cos(angle),
                                                           math.sin(angle))
            return housing_acceleration(force, self.fs, system.housing)
        first = 0 if location == "pinion" else 3
        x, y = self._channels.row(quantity, first), self._channels.row(quantity, first + 1)
        return math.cos(angle) * x + math.sin(angle) * y

    def housing_acceleration(self) -> np.ndarray:
        """Housing acceleration (2, n) in x and y [m/s^2], from the bearing forces of this record.

        One-way: the housing (``system.housing``) is driven by the sum of the bearing forces
        k_b u + c_b u' and does not act back on the 6 DOF. The record is treated as periodic
        (``geardyn.dynamics.housing.housing_acceleration``): exact when it spans whole periods
        of the mesh table (whole pinion revolutions; the hunting period for a gear fault).

        Returns
        -------
        ndarray, shape (2, n)
            Housing acceleration in x and y [m/s^2].
        """
        # k u + c u' at the stored rate, then one filtered row per direction (2 rows, not 12)
        force = self._channels.bearing_force(self._housed())
        return housing_acceleration(force, self.fs, self.system.housing)

    def _housed(self) -> GearSystem:
        """The system, if it has a housing (``system.housing``)."""
        if self.system.housing is None:
            raise GearDesignError(
                "location 'housing' needs a housing on the system; got system.housing = None. "
                "Give one (GearSystem(..., housing=geardyn.dynamics.Housing(20.0, "
                "mount_frequency_hz=300.0))) and simulate again, or apply "
                "geardyn.dynamics.housing_acceleration to bearing_force(system, "
                "response.displacement, response.velocity) of this record")
        return self.system

    def to_xarray(self):
        """An ``xarray.Dataset`` with dims ("dof", "time"), the nominal pinion angle as a second
        time coordinate, and units in the attributes.

        Returns
        -------
        xarray.Dataset
        """
        import xarray as xr

        dof = ("dof", list(DOF_NAMES))
        # the error first: its four rows are kept and copied into the displacement block
        transmission_error = self.transmission_error
        data = {
            "displacement": (("dof", "time"), self.displacement),
            "velocity": (("dof", "time"), self.velocity),
            "acceleration": (("dof", "time"), self.acceleration),
            "mesh_force": ("time", self.mesh_force, {"units": "N"}),
            "transmission_error": ("time", transmission_error, {"units": "m"}),
            "contact_loss": ("time", self.contact_loss),
        }
        coords = {"time": ("time", self.time, {"units": "s"}), "dof": dof,
                  "dof_unit": ("dof", list(DOF_UNITS)),
                  "pinion_angle": ("time", self.pinion_angle, {"units": "rad"})}
        if self.system.housing is not None:
            data["housing_acceleration"] = (("housing_direction", "time"),
                                            self.housing_acceleration(), {"units": "m/s^2"})
            coords["housing_direction"] = ("housing_direction", ["x", "y"])
        ds = xr.Dataset(data, coords=coords)
        ds.attrs.update(fs=self.fs, start_time=self.start_time, time_step=self.time_step,
                        pinion_speed_rpm=self.system.pinion_speed_rpm,
                        pinion_torque=self.system.pinion_torque,
                        faults=repr(self.faults))
        return ds

