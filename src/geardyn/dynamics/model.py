r"""The 6-DOF gear-pair system: its validated spec, the seed's reference rig, the linear model.

DOF order everywhere: ``("x_p", "y_p", "theta_p", "x_g", "y_g", "theta_g")`` -- x along the
friction direction (perpendicular to the line of action), y along the line of action, theta the
vibratory rotation of each gear about its nominal rotation, positive in that gear's own direction
of rotation (so the mesh compression is y = y_p - y_g + R_p theta_p - R_g theta_g).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg

from geardyn._errors import GearDesignError
from geardyn._schema import check_fields, spec_field
from geardyn._validate import require_in_range, require_positive, suggest
from geardyn.dynamics.errors import GearErrors
from geardyn.dynamics.housing import Housing

__all__ = ["DOF_NAMES", "GearSystem", "reference_system"]

DOF_NAMES = ("x_p", "y_p", "theta_p", "x_g", "y_g", "theta_g")
DOF_UNITS = ("m", "m", "rad", "m", "m", "rad")

CONTACT_MODELS = ("geometric", "extended")

BearingValues = tuple[tuple[float, float], tuple[float, float]]


# Physical ranges [SI]: from a 1 mg micro gear to a 1000 t mill gear, from a soft elastomer
# mount to a stiff roller bearing. Outside them the linear model's eigenproblem loses all its
# digits (a 1e-300 kg mass) or the step needed would be below 1e-150 s.
RANGES = {
    "pinion_mass": (1e-6, 1e6), "gear_mass": (1e-6, 1e6),                    # [kg]
    "pinion_inertia": (1e-15, 1e7), "gear_inertia": (1e-15, 1e7),            # [kg m^2]
    "bearing_stiffness": (1e3, 1e16),               # [N/m]; 1e16: the rigid-bearing limit
    "bearing_damping": (0.0, 1e10),                                          # [N s/m]
}


def _bearing_values(name: str, value: Any) -> BearingValues:
    """Normalise a bearing stiffness/damping to ((pinion_x, pinion_y), (gear_x, gear_y))."""
    low, high = RANGES[name]

    def check(label, v):
        return require_in_range(label, v, low, high)

    if isinstance(value, np.ndarray):
        value = value.tolist()
    if not isinstance(value, (list, tuple)):
        v = check(name, value)
        return ((v, v), (v, v))
    if len(value) != 2:
        raise GearDesignError(
            f"{name} must be a scalar, (pinion, gear) or ((pinion_x, pinion_y), (gear_x, gear_y));"
            f" got {value!r}")
    rows = []
    for gear, entry in zip(("pinion", "gear"), value, strict=True):
        if isinstance(entry, (list, tuple)):
            if len(entry) != 2:
                raise GearDesignError(f"{name}[{gear}] must be a scalar or an (x, y) pair; "
                                      f"got {entry!r}")
            x = check(f"{name}[{gear}][x]", entry[0])
            y = check(f"{name}[{gear}][y]", entry[1])
        else:
            x = y = check(f"{name}[{gear}]", entry)
        rows.append((x, y))
    return (rows[0], rows[1])


@dataclass(frozen=True)
class GearSystem:
    r"""A spur gear pair on compliant bearings: everything the 6-DOF model needs but the stiffness.

    Parameters
    ----------
    pair : GearPair
        The gears (``geardyn.GearPair``): base radii, line of action, pitch point.
    pinion_mass, gear_mass : float
        Translating masses m_p, m_g [kg].
    pinion_inertia, gear_inertia : float
        Polar mass moments of inertia I_p, I_g about the gear axes [kg m^2].
    bearing_stiffness : float or sequence
        Support stiffness [N/m]. Accepted shapes: a scalar (all four supports); ``(pinion, gear)``
        with a scalar per gear (both directions); or ``((k_px, k_py), (k_gx, k_gy))`` per gear and
        per direction (x = friction direction, y = line of action). Stored in the last form.
    bearing_damping : float or sequence
        Support damping [N s/m], same shapes as ``bearing_stiffness``; zero allowed.
    mesh_damping_ratio : float
        zeta of the mesh damping c_m = 2 zeta sqrt(k_mean m_e) [-], in [0, 1]. Default 0.07.
    friction_coefficient : float
        Sliding (Coulomb) friction coefficient mu at the teeth [-], in [0, 0.5]. Default 0.05.
    pinion_torque : float
        Driving torque T_p on the pinion [N m], >= 0 (drive flank loaded). The load torque on the
        gear is the balancing T_g = T_p R_g / R_p. Default 20.
    pinion_speed_rpm : float
        Nominal pinion speed [rpm], in (0, 1e5]. Default 1800.
    backlash : float
        Clearance between the back flanks along the line of action [m], >= 0. ``0`` (default)
        means the back flanks are not modelled: separated teeth fly freely (the seed's model);
        ``b > 0`` adds back-side contact when y < -b.
    contact : {"geometric", "extended"}
        Tooth-contact model. ``"extended"``: each pair carries K_i max(0, y - e_i), with e_i
        its no-load gap (``geardyn.geometry.contact.no_load_gap``): 0 on the path of contact,
        the corner gap before A and after E, so pairs engage early and leave late under load
        (``docs/dynamics.md``: the missing-tooth shock falls 170-fold, the 20 f_m line 3.6-fold).
        Default: physically the teeth meet before the path of contact under load, and without
        it a missing tooth gives a 0.9 mm overlap and 7e5 m/s^2. ``"geometric"``: the seed's
        F = k_m(t) y with pairs only on [A, E], bit for bit the model before extended contact.
    housing : Housing, optional
        The gearbox housing on its mounts (``geardyn.dynamics.housing.Housing``), driven one-way
        by the bearing forces; needed for ``Response.signal(location="housing")``. Default None.
    errors : GearErrors, optional
        Runout and pitch errors of the gears (``geardyn.dynamics.errors.GearErrors``), a
        displacement excitation through each pair's no-load gap; needs ``contact="extended"``.
        Default None: perfect gears.

    Notes
    -----
    Equations of motion: see ``geardyn.dynamics._kernels.rhs`` and ``docs/dynamics.md``. The
    equivalent torsional mass is

    .. math:: m_e = \frac{I_p I_g}{I_p R_g^2 + I_g R_p^2}.

    References
    ----------
    .. [1] The seed paper, "Research on multi-fault dynamic response of spur gears considering
       tooth root transition curve", equations of motion (corrected as in the user guide,
       :doc:`/dynamics`).

    Examples
    --------
    >>> import math
    >>> import geardyn
    >>> system = geardyn.reference_system()
    >>> k = 4e8   # about the mean TVMS of the reference pair [N/m]
    >>> c_m = system.mesh_damping(k)
    >>> math.isclose(c_m, 2 * system.mesh_damping_ratio * math.sqrt(k * system.equivalent_mass))
    True
    >>> f = system.natural_frequencies_hz(k)
    >>> f.size, round(float(f[-1]) / 1e3, 1)   # five elastic modes, the mesh mode near 13 kHz
    (5, 13.0)
    """

    pair: Any = spec_field(kind="spec")
    pinion_mass: float = spec_field(unit="kg", low=RANGES["pinion_mass"][0],
                                    high=RANGES["pinion_mass"][1])
    gear_mass: float = spec_field(unit="kg", low=RANGES["gear_mass"][0],
                                  high=RANGES["gear_mass"][1])
    pinion_inertia: float = spec_field(unit="kg m^2", low=RANGES["pinion_inertia"][0],
                                       high=RANGES["pinion_inertia"][1])
    gear_inertia: float = spec_field(unit="kg m^2", low=RANGES["gear_inertia"][0],
                                     high=RANGES["gear_inertia"][1])
    # a number (all four supports) or per gear and direction, each in the range
    bearing_stiffness: Any = spec_field(kind="real_or_list", unit="N/m",
                                        low=RANGES["bearing_stiffness"][0],
                                        high=RANGES["bearing_stiffness"][1])
    bearing_damping: Any = spec_field(kind="real_or_list", unit="N s/m",
                                      low=RANGES["bearing_damping"][0],
                                      high=RANGES["bearing_damping"][1])
    mesh_damping_ratio: float = spec_field(0.07, low=0.0, high=1.0)
    friction_coefficient: float = spec_field(0.05, low=0.0, high=0.5)
    pinion_torque: float = spec_field(20.0, unit="N m", low=0.0)
    pinion_speed_rpm: float = spec_field(1800.0, unit="rpm", low=0.0, high=1e5, low_open=True)
    backlash: float = spec_field(0.0, unit="m", low=0.0, high=1e-3)
    housing: Any = spec_field(None, kind="spec", optional=True)
    contact: str = spec_field("extended", kind="str", choices=CONTACT_MODELS)
    errors: Any = spec_field(None, kind="spec", optional=True)

    def __post_init__(self):
        for attr in ("line_of_action_length", "pitch_point_position", "pinion", "gear"):
            if not hasattr(self.pair, attr):
                raise GearDesignError(f"pair must be a geardyn.GearPair (with .{attr}); "
                                      f"got {type(self.pair).__name__}")
        set_ = object.__setattr__
        check_fields(self)  # the scalar fields, from their declared ranges
        set_(self, "bearing_stiffness",
             _bearing_values("bearing_stiffness", self.bearing_stiffness))
        set_(self, "bearing_damping",
             _bearing_values("bearing_damping", self.bearing_damping))
        if self.housing is not None and not isinstance(self.housing, Housing):
            raise GearDesignError(f"housing must be a geardyn.dynamics.housing.Housing or None; "
                                  f"got {type(self.housing).__name__}")
        if self.errors is not None:
            if not isinstance(self.errors, GearErrors):
                raise GearDesignError(f"errors must be a geardyn.GearErrors or None; got "
                                      f"{type(self.errors).__name__}")
            self.errors.check(self.pair)
            if self.contact == "geometric" and not self.errors.is_zero:
                raise GearDesignError(
                    "errors need contact='extended' (they act through each pair's no-load gap; "
                    "the geometric model has one compression for all pairs); got "
                    "contact='geometric'")

    # -- derived quantities (SI) ---------------------------------------------------------------
    @property
    def pinion_base_radius(self) -> float:
        """R_p [m]."""
        return float(self.pair.pinion.base_radius)

    @property
    def gear_base_radius(self) -> float:
        """R_g [m]."""
        return float(self.pair.gear.base_radius)

    @property
    def gear_torque(self) -> float:
        """Load torque T_g = T_p R_g / R_p that balances the drive [N m]."""
        return self.pinion_torque * self.gear_base_radius / self.pinion_base_radius

    @property
    def omega_pinion(self) -> float:
        """Nominal pinion speed [rad/s]."""
        return self.pinion_speed_rpm * 2.0 * math.pi / 60.0

    @property
    def pinion_rotation_hz(self) -> float:
        """Pinion shaft frequency f_p [Hz]."""
        return self.pinion_speed_rpm / 60.0

    @property
    def mesh_frequency_hz(self) -> float:
        """Mesh frequency f_m = z_p f_p [Hz]."""
        return self.pair.pinion.teeth * self.pinion_rotation_hz

    @property
    def equivalent_mass(self) -> float:
        """Torsional equivalent mass m_e = I_p I_g / (I_p R_g^2 + I_g R_p^2) [kg]."""
        r_p, r_g = self.pinion_base_radius, self.gear_base_radius
        return (self.pinion_inertia * self.gear_inertia
                / (self.pinion_inertia * r_g**2 + self.gear_inertia * r_p**2))

    def mesh_damping(self, mean_mesh_stiffness: float) -> float:
        """c_m = 2 zeta sqrt(k_mean m_e) [N s/m] for a mean mesh stiffness [N/m].

        Parameters
        ----------
        mean_mesh_stiffness : float
            k_mean [N/m], e.g. ``mesh_stiffness(...).mean``.

        Returns
        -------
        float
            c_m [N s/m].
        """
        k_mean = require_positive("mean_mesh_stiffness", mean_mesh_stiffness)
        return 2.0 * self.mesh_damping_ratio * math.sqrt(k_mean * self.equivalent_mass)

    # -- linearised model ---------------------------------------------------------------------
    def linear_matrices(self, mesh_stiffness: float, mesh_damping: float | None = None):
        r"""Mass, damping and stiffness matrices (6, 6) of the model linearised in contact.

        Parameters
        ----------
        mesh_stiffness : float
            Constant mesh stiffness k [N/m] (e.g. the maximum or the mean of the TVMS).
        mesh_damping : float, optional
            c_m [N s/m]; default ``mesh_damping(mesh_stiffness)``.

        Returns
        -------
        (M, C, K) : tuple of ndarray
            In the DOF order ``DOF_NAMES``; friction is left out (it makes K non-symmetric by a
            term of order mu).

        Notes
        -----
        With g = (0, 1, R_p, 0, -1, -R_g) the mesh compression y = g . q, the mesh adds
        k g g^T to K and c_m g g^T to C; the bearings add their diagonal.
        """
        k = require_positive("mesh_stiffness", mesh_stiffness)
        c_m = self.mesh_damping(k) if mesh_damping is None else require_positive(
            "mesh_damping", mesh_damping, allow_zero=True)
        g = np.array([0.0, 1.0, self.pinion_base_radius, 0.0, -1.0, -self.gear_base_radius])
        (k_px, k_py), (k_gx, k_gy) = self.bearing_stiffness
        (c_px, c_py), (c_gx, c_gy) = self.bearing_damping
        mass = np.diag([self.pinion_mass, self.pinion_mass, self.pinion_inertia,
                        self.gear_mass, self.gear_mass, self.gear_inertia])
        damping = np.diag([c_px, c_py, 0.0, c_gx, c_gy, 0.0]) + c_m * np.outer(g, g)
        stiffness = np.diag([k_px, k_py, 0.0, k_gx, k_gy, 0.0]) + k * np.outer(g, g)
        return mass, damping, stiffness

    def natural_frequencies_hz(self, mesh_stiffness: float) -> np.ndarray:
        """The five elastic undamped natural frequencies [Hz], ascending, at a mesh stiffness [N/m].

        The sixth eigenvalue, zero, is the rigid-body rotation, which the model removes.

        Parameters
        ----------
        mesh_stiffness : float
            Constant mesh stiffness k [N/m].

        Returns
        -------
        ndarray, shape (5,)
            Natural frequencies [Hz].
        """
        mass, _, stiffness = self.linear_matrices(mesh_stiffness, 0.0)
        omega2 = scipy.linalg.eigh(stiffness, mass, eigvals_only=True)
        return np.sqrt(np.clip(np.sort(omega2)[1:], 0.0, None)) / (2.0 * math.pi)

    def decay_rates(self, mesh_stiffness: float, mesh_damping: float) -> np.ndarray:
        """Modal decay rates -Re(lambda) [1/s] of the damped linear model, rigid mode excluded.

        Parameters
        ----------
        mesh_stiffness : float
            Constant mesh stiffness k [N/m].
        mesh_damping : float
            c_m [N s/m].

        Returns
        -------
        ndarray, shape (10,)
            -Re(lambda) of the complex-conjugate eigenvalues, ascending [1/s].
        """
        mass, damping, stiffness = self.linear_matrices(mesh_stiffness, mesh_damping)
        inv_m = np.diag(1.0 / np.diag(mass))
        state = np.block([[np.zeros((6, 6)), np.eye(6)], [-inv_m @ stiffness, -inv_m @ damping]])
        eig = np.linalg.eigvals(state)
        elastic = eig[np.argsort(np.abs(eig))[2:]]  # drop the rigid rotation's double zero
        return np.sort(-elastic.real)


def reference_system(**overrides: Any) -> GearSystem:
    r"""The seed's test rig, with every value the paper leaves open chosen and justified.

    From the seed's table: 23/84 teeth, module 2 mm, 20 deg, face width 20 mm, masses
    0.22 / 1.90 kg, inertias 4.858e-5 / 3.509e-3 kg m^2, pinion 1800 rpm (f_p = 30 Hz,
    f_m = 690 Hz). Chosen here:

    - Material ``STEEL`` (E = 206 GPa, nu = 0.3, rho = 7850 kg/m^3) and the ISO 53 A basic rack
      (the geometry defaults).
    - Bores: pinion 10 mm, gear 20 mm radius (20 and 40 mm shafts, sized for the torque below with
      a wide margin). They set the Sainsot foundation term through h_fi = r_f / r_int = 2.05 and
      4.08, inside the fit's 1.4-7 range. (The table's masses and inertias are used as given: they
      include hub and shaft and do not follow from a plain ring.)
    - Pinion torque 20 N m: a line load of about 46 N/mm (F = T_p / R_p = 925 N over 20 mm), a
      moderate test-rig load, static mesh deflection of a few micrometres.
    - Bearing stiffness 1e8 N/m in both directions for both gears, the usual value for rolling
      bearings in lumped gear models (e.g. Chaari et al. 2009; Mohammed et al. 2013).
    - Bearing damping from a 5 % modal ratio on each support, c = 2 (0.05) sqrt(k m):
      469 N s/m (pinion), 1378 N s/m (gear).
    - Friction coefficient 0.05 (lubricated, ground steel teeth: 0.03-0.1).
    - Mesh damping ratio 0.07 (0.05-0.1 is usual; :doc:`/references`).
    - Backlash 0.1 mm along the line of action, a usual normal backlash for m = 2 mm at this
      centre distance (0.05-0.2 mm). It only matters when the teeth separate: after the
      missing-tooth impact the pinion rebounds onto its back flanks instead of flying freely
      through the gear teeth.
    - Housing (the seed gives none; it only says the signals were measured on the housing):
      ``Housing(20.0, mount_frequency_hz=300.0, damping_ratio=0.05)``. 20 kg: a cast-iron shell
      around a 107 mm centre distance, about 300 x 200 x 150 mm with 8 mm walls (0.27 m^2 x
      8 mm x 7200 kg/m^3 = 15.5 kg) plus covers and bearing seats. 300 Hz: the rigid-body mode
      of a small gearbox bolted or stiffly mounted on a bedplate lies at a few hundred Hz, below
      the mesh frequency (690 Hz), so the mesh harmonics are heard above the mount resonance.
      zeta = 0.05: a bolted joint with some damping. The mass ratio (0.22 + 1.90) / 20 = 0.11
      sets the error of the one-way coupling (docs/dynamics.md).

    Parameters
    ----------
    **overrides
        Any ``GearSystem`` field, replacing the value above.

    Returns
    -------
    GearSystem

    Examples
    --------
    >>> import geardyn
    >>> system = geardyn.reference_system()
    >>> system.pair.pinion.teeth, system.pair.gear.teeth, system.pinion_speed_rpm
    (23, 84, 1800.0)
    >>> geardyn.reference_system(pinion_torque=50.0).pinion_torque   # any field overridden
    50.0
    """
    from geardyn.geometry.spec import STEEL, Gear, GearPair

    pinion = Gear(23, 2e-3, 20e-3, bore_radius=10e-3, material=STEEL)
    gear = Gear(84, 2e-3, 20e-3, bore_radius=20e-3, material=STEEL)
    bearing_stiffness = 1e8
    zeta_bearing = 0.05
    c_p = round(2 * zeta_bearing * math.sqrt(bearing_stiffness * 0.22))
    c_g = round(2 * zeta_bearing * math.sqrt(bearing_stiffness * 1.90))
    values: dict[str, Any] = dict(
        pair=GearPair(pinion, gear),
        pinion_mass=0.22, gear_mass=1.90,
        pinion_inertia=4.858e-5, gear_inertia=3.509e-3,
        bearing_stiffness=bearing_stiffness,
        bearing_damping=((c_p, c_p), (c_g, c_g)),
        mesh_damping_ratio=0.07, friction_coefficient=0.05,
        pinion_torque=20.0, pinion_speed_rpm=1800.0, backlash=0.1e-3,
        housing=Housing(20.0, mount_frequency_hz=300.0, damping_ratio=0.05),
    )
    fields = [f.name for f in dataclasses.fields(GearSystem) if f.init]
    for key in overrides:
        if key not in fields:
            raise GearDesignError(f"reference_system() takes GearSystem fields: "
                                  f"{', '.join(fields)}; got {key!r}{suggest(key, fields)}")
    values.update(overrides)
    return GearSystem(**values)
