"""One simulated measurement, from the faults to the noisy sensor signal: :class:`Scenario`.

Every caller that turns a description into signals -- the seed study (``geardyn.study``), the
datasets (``geardyn.datasets.sample``), ``geardyn simulate`` and the examples -- builds a
:class:`Scenario` and calls :meth:`Scenario.run`; nothing above this module calls
``geardyn.simulate`` directly, and nothing in it parses text (``geardyn.config`` turns a TOML
config into a Scenario with ``SimulationConfig.scenario()``).

The pipeline of :meth:`Scenario.run` is a chain of small named steps, so that each can be tested
alone and later stages slot in at a named place:

1. :func:`record_revolutions` -- the length of the stiffness record: the faults' period
   (``geardyn.faults.fault_period_revolutions``: 1 pinion revolution, or the hunting period as
   soon as a gear tooth is faulted), or the explicit ``StiffnessOptions.revolutions``;
2. :func:`scenario_stiffness` -- ``geardyn.mesh_stiffness`` over that record (cached per pair,
   faults and options: a sweep reuses one record for every operating point);
3. :func:`simulate_response` -- ``geardyn.simulate`` of the system with that record;
4. :func:`measure` -- the sensor signal (location, direction, quantity) of the response;
5. :func:`add_measurement_noise` -- seeded white noise at ``Noise.snr_db``.

The measurement chain (``geardyn.measurement``, issue 17) is the ``chain`` field: its speed
fluctuation drives step 3 (``simulate(..., speed_ratio=...)``, the stiffness read at the
integrated shaft angle), its lines, impacts, sensor path and coloured noise go on the clean
sensor signal between steps 4 and 5 (:func:`apply_measurement_chain`), drawn from the noise's
seed (its own streams, so the white noise stays the same draw).

"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from geardyn._errors import GearDesignError
from geardyn._schema import (
    DEFAULT_SENSOR_LOCATION,
    SENSOR_LOCATIONS,
    SENSOR_QUANTITIES,
    SENSOR_UNITS,
    check_fields,
    spec_field,
)
from geardyn._validate import require_int
from geardyn.dynamics.model import GearSystem
from geardyn.faults import check_faults, fault_period_revolutions
from geardyn.faults.spec import FAULT_KINDS
from geardyn.geometry.contact import MAX_POINTS_PER_MESH, MAX_REVOLUTIONS
from geardyn.stiffness.potential_energy import ELASTICITY, ROOT_MODELS
from geardyn.stiffness.tvms import DEFAULT_POINTS_PER_MESH, STIFFNESS_MODELS, mesh_stiffness

__all__ = [
    "Noise",
    "Scenario",
    "ScenarioResult",
    "Sensor",
    "StiffnessOptions",
    "add_measurement_noise",
    "apply_measurement_chain",
    "chain_seed",
    "chain_speed_ratio",
    "measure",
    "record_revolutions",
    "scenario_stiffness",
    "simulate_response",
]

_FAULT_CLASSES = tuple(FAULT_KINDS.values())


@dataclass(frozen=True)
class StiffnessOptions:
    """How the mesh stiffness record is computed (``geardyn.mesh_stiffness`` arguments).

    Parameters
    ----------
    points_per_mesh : int
        Angle steps per mesh period 2 pi / z_p.
    root : {"trochoid", "simplified"}
        Root model of the tooth (faults need ``"trochoid"``).
    elasticity : {"plane_strain", "plane_stress"}
    extension_gap : float
        Largest no-load gap of the extension-zone pairs kept in the record's slots [m]
        (0: the path of contact only; the extended-contact dynamics rebuild the zones from the
        geometry either way).
    model : {"pe", "fe"}
        Stiffness model (``geardyn.mesh_stiffness(model=...)``): ``"pe"``, the potential-energy
        method; ``"fe"``, plane finite elements with coupled load sharing.
    revolutions : int or None
        Pinion revolutions of the record; None (default) = the faults' period.

    Examples
    --------
    >>> from geardyn.scenario import StiffnessOptions
    >>> StiffnessOptions(points_per_mesh=100).as_kwargs()["points_per_mesh"]
    100
    """

    points_per_mesh: int = spec_field(DEFAULT_POINTS_PER_MESH, kind="int", low=4,
                                      high=MAX_POINTS_PER_MESH)
    root: str = spec_field("trochoid", kind="str", choices=ROOT_MODELS)
    elasticity: str = spec_field("plane_strain", kind="str", choices=ELASTICITY)
    extension_gap: float = spec_field(0.0, unit="m", low=0.0, high=1e-3)
    model: str = spec_field("pe", kind="str", choices=STIFFNESS_MODELS)
    revolutions: int | None = spec_field(None, kind="int", low=1, high=MAX_REVOLUTIONS,
                                         optional=True)

    def __post_init__(self):
        check_fields(self)

    def as_kwargs(self) -> dict[str, Any]:
        """The ``mesh_stiffness`` keyword arguments.

        Returns
        -------
        dict
            Field name -> value; ``revolutions`` only when given.
        """
        out = dataclasses.asdict(self)
        if out["revolutions"] is None:
            del out["revolutions"]
        return out


@dataclass(frozen=True)
class Sensor:
    """Where and what the accelerometer measures.

    Parameters
    ----------
    location : {"housing", "pinion", "gear"}
        On the housing (default, as the seed measured "radially on the gearbox housing"; needs
        ``GearSystem.housing``), or on a gear's bearing.
    direction_deg : float or None
        Sensor axis from the x (friction) towards the y (line of action) axis [deg]; None = 90,
        along the line of action.
    quantity : {"acceleration", "velocity", "displacement"}
        [m/s^2, m/s, m]; the housing measures acceleration only.

    Examples
    --------
    >>> from geardyn.scenario import Sensor
    >>> Sensor().location, Sensor(location="pinion", quantity="velocity").units
    ('housing', 'm/s')
    """

    location: str = spec_field(DEFAULT_SENSOR_LOCATION, kind="str", choices=SENSOR_LOCATIONS)
    direction_deg: float | None = spec_field(None, unit="deg", low=-360.0, high=360.0,
                                             optional=True)
    quantity: str = spec_field("acceleration", kind="str", choices=SENSOR_QUANTITIES)

    def __post_init__(self):
        check_fields(self, prefix="sensor ")
        if self.location == "housing" and self.quantity != "acceleration":
            raise GearDesignError(f"sensor quantity must be 'acceleration' for location "
                                  f"'housing' (an accelerometer on the housing); got "
                                  f"{self.quantity!r}")

    @property
    def units(self) -> str:
        """Unit of the signal."""
        return SENSOR_UNITS[self.quantity]


@dataclass(frozen=True)
class Noise:
    """White Gaussian measurement noise (``geardyn.signals.add_noise``).

    Parameters
    ----------
    snr_db : float or None
        Signal-to-noise ratio [dB], in [-60, 200]; None or ``inf`` = no noise.
    seed : int or tuple of int
        Seed of ``numpy.random.default_rng``: an int, or a tuple of ints, the entropy of a
        ``SeedSequence`` (a dataset uses ``(spec seed, sample index)``).

    Examples
    --------
    >>> from geardyn.scenario import Noise
    >>> Noise(20.0, seed=(2026, 7)).active, Noise().active
    (True, False)
    """

    snr_db: float | None = spec_field(None, unit="dB", low=-60.0, high=200.0, optional=True)
    seed: int | tuple[int, ...] = spec_field(0, kind="int", low=0)

    def __post_init__(self):
        if self.snr_db != math.inf:
            check_fields(self, ("snr_db",))
        seed = self.seed
        if isinstance(seed, (list, tuple)):
            seed = tuple(require_int("noise seed", s, 0, None) for s in seed)
        else:
            seed = require_int("noise seed", seed, 0, None)
        object.__setattr__(self, "seed", seed)

    @property
    def active(self) -> bool:
        """True when noise is added (a finite ``snr_db``)."""
        return self.snr_db is not None and math.isfinite(self.snr_db)

    def rng(self) -> np.random.Generator:
        """A fresh generator of this seed.

        Returns
        -------
        numpy.random.Generator
            ``default_rng(seed)``, or of ``SeedSequence(seed)`` for a tuple seed.
        """
        return np.random.default_rng(list(self.seed) if isinstance(self.seed, tuple)
                                     else self.seed)


def _reference_system() -> GearSystem:
    from geardyn.dynamics.model import reference_system

    return reference_system()


@dataclass(frozen=True)
class Scenario:
    """One simulated measurement: system, faults, stiffness, sensor, sampling, noise.

    Parameters
    ----------
    system : GearSystem
        The rig and its operating point (default: ``geardyn.reference_system()``).
    faults : sequence of RootCrack, SurfacePit, MissingTooth
        Checked against the pair (``geardyn.faults.check_faults``).
    stiffness : StiffnessOptions
    sensor : Sensor
    duration : float
        Length of the record after settling [s], in (0, 3600].
    fs : float
        Sampling rate [Hz] (51.2 kHz: the seed's accelerometer).
    settle : float or None
        Discarded start-up time [s]; None: ``geardyn.simulate`` chooses (whole revolutions).
    noise : Noise
        Measurement noise on the sensor signal (default: none).
    chain : MeasurementChain, optional
        The measurement chain (``geardyn.measurement.MeasurementChain``): speed fluctuation,
        shaft-order and other lines, impacts, sensor path, coloured noise; None (default):
        none, the seed's model.

    Examples
    --------
    >>> import geardyn
    >>> scenario = geardyn.Scenario(faults=(geardyn.MissingTooth(gear="gear", tooth=40),),
    ...                             duration=0.01, settle=0.0)
    >>> result = scenario.run()
    >>> result.stiffness.revolutions, result.signal.size   # the hunting period of 23/84
    (84, 512)
    """

    system: GearSystem = spec_field(default_factory=_reference_system, kind="spec")
    faults: tuple = spec_field((), kind="spec")
    stiffness: StiffnessOptions = spec_field(default_factory=StiffnessOptions, kind="spec")
    sensor: Sensor = spec_field(default_factory=Sensor, kind="spec")
    duration: float = spec_field(1.0, unit="s", low=0.0, high=3600.0, low_open=True)
    fs: float = spec_field(51200.0, unit="Hz", low=0.0, high=1e8, low_open=True)
    settle: float | None = spec_field(None, unit="s", low=0.0, high=3600.0, optional=True)
    noise: Noise = spec_field(default_factory=Noise, kind="spec")
    chain: Any = spec_field(None, kind="spec", optional=True)

    def __post_init__(self):
        put = object.__setattr__
        if not isinstance(self.system, GearSystem):
            raise GearDesignError(f"system must be a GearSystem; got "
                                  f"{type(self.system).__name__}")
        faults = tuple(self.faults)
        for i, fault in enumerate(faults):
            if not isinstance(fault, _FAULT_CLASSES):
                raise GearDesignError(f"faults[{i}] must be a RootCrack, SurfacePit or "
                                      f"MissingTooth; got {type(fault).__name__}")
        if faults:
            check_faults(self.system.pair, faults)
        put(self, "faults", faults)
        for name, cls in (("stiffness", StiffnessOptions), ("sensor", Sensor), ("noise", Noise)):
            if not isinstance(getattr(self, name), cls):
                raise GearDesignError(f"{name} must be a {cls.__name__}; got "
                                      f"{type(getattr(self, name)).__name__}")
        check_fields(self)
        if self.chain is not None:
            from geardyn.measurement.chain import MeasurementChain

            if not isinstance(self.chain, MeasurementChain):
                raise GearDesignError(f"chain must be a geardyn.measurement.MeasurementChain or "
                                      f"None; got {type(self.chain).__name__}")
            if self.chain.is_identity:
                put(self, "chain", None)
            else:  # a tone above Nyquist or a pink floor from 0 Hz: refused now, not after a run
                self.chain.check_rate(self.fs, self.n_samples)
        if self.sensor.location == "housing" and self.system.housing is None:
            raise GearDesignError("sensor location 'housing' needs system.housing; got None "
                                  "(give GearSystem a Housing, or Sensor(location='pinion'))")

    def replace(self, **changes) -> Scenario:
        """A copy with some fields changed (validated again).

        Parameters
        ----------
        **changes
            Field name -> new value.

        Returns
        -------
        Scenario
        """
        return dataclasses.replace(self, **changes)

    @property
    def units(self) -> str:
        """Unit of the recorded signal: the sensor quantity's (``Sensor.units``), scaled by
        the chain's sensor sensitivity when it is not 1 (``"0.0102 x m/s^2"``: 10.2 mV/(m/s^2)
        gives volts)."""
        units = self.sensor.units
        path = None if self.chain is None else self.chain.sensor
        if path is not None and path.sensitivity != 1.0:
            return f"{path.sensitivity:g} x {units}"
        return units

    @property
    def n_samples(self) -> int:
        """Samples in the record: round(duration fs)."""
        return max(1, round(self.duration * self.fs))

    def labels(self) -> dict[str, Any]:
        """What a label of this scenario's signal states.

        Returns
        -------
        dict
            ``faults``, ``pinion_speed_rpm``, ``pinion_torque``, ``friction_coefficient``,
            ``sensor``, ``snr_db``, and the chain's parameters (``chain.<part>.<field>``,
            ``MeasurementChain.labels``) when there is one.
        """
        out = {"faults": self.faults, "pinion_speed_rpm": self.system.pinion_speed_rpm,
               "pinion_torque": self.system.pinion_torque,
               "friction_coefficient": self.system.friction_coefficient,
               "sensor": self.sensor, "snr_db": self.noise.snr_db}
        if self.chain is not None:
            out.update(self.chain.labels())
        return out

    def mesh_stiffness(self):
        """The stiffness record of steps 1-2.

        Returns
        -------
        MeshStiffness
            Over :func:`record_revolutions` pinion revolutions, with the scenario's faults.
        """
        return scenario_stiffness(self)

    def run(self, progress=None) -> ScenarioResult:
        """Stiffness record, dynamics, sensor signal and noise (see the module docstring).

        Parameters
        ----------
        progress : callable, optional
            ``progress(step)`` is called with ``"stiffness"`` and ``"dynamics"`` as each of
            those steps starts (for a progress bar or timings).

        Returns
        -------
        ScenarioResult
        """
        step = progress or (lambda _step: None)
        step("stiffness")
        stiffness = scenario_stiffness(self)
        step("dynamics")
        response = simulate_response(self, stiffness)
        clean = measure(response, self.sensor)
        recorded = apply_measurement_chain(self, response, clean)
        if recorded is not None:
            clean = recorded.signal
        signal = add_measurement_noise(clean, self.noise)
        return ScenarioResult(scenario=self, stiffness=stiffness, response=response,
                              clean_signal=clean, signal=signal, recorded=recorded)


@dataclass(frozen=True, eq=False)
class ScenarioResult:
    """What :meth:`Scenario.run` returns: the signals and, beside them, their labels.

    Attributes
    ----------
    scenario : Scenario
        Everything the signals were made from (faults, operating point, sensor, noise).
    stiffness : MeshStiffness
        The record simulated (its ``faults`` are the scenario's).
    response : Response
        The full dynamic response.
    clean_signal : ndarray (n,)
        The sensor signal before noise [``units``].
    signal : ndarray (n,)
        The measured signal: ``clean_signal`` plus the scenario's noise.
    recorded : MeasuredSignal or None
        With a measurement chain: the chain's record (its signal is ``clean_signal``; the
        pinion angle, speed ratio and tacho the dynamics followed). None without one.

    Examples
    --------
    >>> import geardyn
    >>> result = geardyn.Scenario(duration=0.01, settle=0.0).run()
    >>> noisy = result.with_noise(geardyn.Noise(snr_db=10.0, seed=1))
    >>> bool((noisy.signal != result.clean_signal).all()), noisy.labels()["snr_db"]
    (True, 10.0)
    """

    scenario: Scenario
    stiffness: Any
    response: Any
    clean_signal: np.ndarray
    signal: np.ndarray
    recorded: Any = None

    @property
    def faults(self) -> tuple:
        return self.scenario.faults

    @property
    def system(self) -> GearSystem:
        return self.scenario.system

    @property
    def fs(self) -> float:
        return self.scenario.fs

    @property
    def units(self) -> str:
        """Unit of ``signal``: the sensor quantity's, times the chain's sensitivity if any."""
        return self.scenario.units

    @property
    def time_start(self) -> float:
        """Integration time of the first sample [s] (the settling time): the pinion is then at
        angle omega t_start, a whole number of turns with the default settle."""
        return float(self.response.start_time) + float(self.response.time[0])

    @property
    def mesh_force(self) -> np.ndarray:
        return np.asarray(self.response.mesh_force)

    @property
    def transmission_error(self) -> np.ndarray:
        return np.asarray(self.response.transmission_error)

    @property
    def contact_loss(self) -> np.ndarray:
        return np.asarray(self.response.contact_loss)

    def labels(self) -> dict[str, Any]:
        """The scenario's labels (:meth:`Scenario.labels`).

        Returns
        -------
        dict
        """
        return self.scenario.labels()

    def with_noise(self, noise: Noise) -> ScenarioResult:
        """The same run measured with other noise (no new simulation): a dataset's replicates.

        Parameters
        ----------
        noise : Noise

        Returns
        -------
        ScenarioResult
            With ``scenario.noise`` = ``noise`` and the new ``signal``.
        """
        scenario = dataclasses.replace(self.scenario, noise=noise)
        return dataclasses.replace(self, scenario=scenario,
                                   signal=add_measurement_noise(self.clean_signal, noise))


# --- the steps ------------------------------------------------------------------------------


def record_revolutions(scenario: Scenario) -> int:
    """Step 1: pinion revolutions of the stiffness record.

    Parameters
    ----------
    scenario : Scenario

    Returns
    -------
    int
        ``StiffnessOptions.revolutions`` when given, else the faults' period
        (``geardyn.faults.fault_period_revolutions``).

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.scenario import record_revolutions
    >>> record_revolutions(geardyn.Scenario(faults=(geardyn.RootCrack(gear="gear"),)))
    84
    """
    if scenario.stiffness.revolutions is not None:
        return scenario.stiffness.revolutions
    return fault_period_revolutions(scenario.system.pair, scenario.faults)


@lru_cache(maxsize=64)
def _stiffness(pair, faults: tuple, options: StiffnessOptions, revolutions: int):
    # independent of speed, torque, friction, sensor and noise: one record per fault case
    kwargs = options.as_kwargs()
    kwargs["revolutions"] = revolutions
    return mesh_stiffness(pair, faults=faults, **kwargs)


def scenario_stiffness(scenario: Scenario):
    """Step 2: the ``MeshStiffness`` record of the scenario's pair, faults and options.

    Cached on the (frozen, hashable) pair, faults and options, so that the operating points of
    one fault case share one record.

    Parameters
    ----------
    scenario : Scenario

    Returns
    -------
    MeshStiffness

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.scenario import scenario_stiffness
    >>> record = scenario_stiffness(geardyn.Scenario())
    >>> record.revolutions, record is scenario_stiffness(geardyn.Scenario(duration=2.0))
    (1, True)
    """
    return _stiffness(scenario.system.pair, scenario.faults, scenario.stiffness,
                      record_revolutions(scenario))


def simulate_response(scenario: Scenario, stiffness):
    """Step 3: ``geardyn.simulate`` of the scenario's system with the record ``stiffness``.

    Parameters
    ----------
    scenario : Scenario
    stiffness : MeshStiffness
        From :func:`scenario_stiffness` (its faults must be the scenario's).

    Returns
    -------
    Response

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.scenario import scenario_stiffness, simulate_response
    >>> scenario = geardyn.Scenario(duration=0.01, settle=0.0)
    >>> simulate_response(scenario, scenario_stiffness(scenario)).mesh_force.size
    512
    """
    from geardyn.dynamics.simulate import simulate

    ratio = chain_speed_ratio(scenario)
    options = {} if ratio is None else {"speed_ratio": ratio}
    return simulate(scenario.system, scenario.duration, faults=scenario.faults, fs=scenario.fs,
                    settle=scenario.settle, stiffness=stiffness, **options)


def chain_seed(scenario: Scenario) -> np.random.SeedSequence:
    """The seed of the chain's random parts: the noise seed's entropy on its own spawn key.

    Parameters
    ----------
    scenario : Scenario

    Returns
    -------
    numpy.random.SeedSequence
        ``SeedSequence(noise seed, spawn_key=(17,))``: independent of the white noise's
        stream, the same for the same sample whoever computes it.

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.scenario import chain_seed
    >>> chain_seed(geardyn.Scenario(noise=geardyn.Noise(seed=(3, 7)))).entropy
    [3, 7]
    """
    seed = scenario.noise.seed
    entropy = list(seed) if isinstance(seed, tuple) else int(seed)
    return np.random.SeedSequence(entropy, spawn_key=(17,))


def chain_speed_ratio(scenario: Scenario):
    """The speed ratio of the chain's fluctuation on the output grid, or None (constant).

    Parameters
    ----------
    scenario : Scenario

    Returns
    -------
    ndarray (n,) or None

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.measurement import MeasurementChain, SpeedFluctuation
    >>> from geardyn.scenario import chain_speed_ratio
    >>> chain = MeasurementChain(speed=SpeedFluctuation(periodic_amplitude=0.01))
    >>> ratio = chain_speed_ratio(geardyn.Scenario(duration=0.1, chain=chain))
    >>> ratio.size, round(float(ratio.max()), 3)
    (5120, 1.01)
    """
    chain = scenario.chain
    if chain is None or chain.speed is None or chain.speed.is_constant:
        return None
    from geardyn.measurement.chain import speed_profile

    return speed_profile(chain, scenario.n_samples, scenario.fs,
                         scenario.system.pinion_speed_rpm, chain_seed(scenario)).ratio


def apply_measurement_chain(scenario: Scenario, response, clean: np.ndarray):
    """Between steps 4 and 5: the chain's lines, impacts, sensor path and coloured noise.

    Parameters
    ----------
    scenario : Scenario
    response : Response
        Of step 3 (its ``pinion_angle`` follows the speed fluctuation).
    clean : ndarray (n,)
        The clean sensor signal of step 4.

    Returns
    -------
    MeasuredSignal or None
        None without a chain.

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.measurement import MeasurementChain, ToneLine
    >>> scenario = geardyn.Scenario(duration=0.05, settle=0.0,
    ...                             chain=MeasurementChain(tones=[ToneLine(171.6, -20.0)]))
    >>> result = scenario.run()
    >>> result.recorded.labels["chain.tones[0].frequency_hz"]
    171.6
    """
    chain = scenario.chain
    if chain is None:
        return None
    from geardyn.measurement.chain import apply_chain

    pair = scenario.system.pair
    ratio = chain_speed_ratio(scenario)
    return apply_chain(chain, clean, scenario.fs, np.asarray(response.pinion_angle)[:clean.size],
                       gear_ratio=pair.gear.teeth / pair.pinion.teeth, seed=chain_seed(scenario),
                       speed_ratio_used=np.ones(clean.size) if ratio is None else ratio)


def measure(response, sensor: Sensor) -> np.ndarray:
    """Step 4: the clean sensor signal of a response.

    Parameters
    ----------
    response : Response
    sensor : Sensor

    Returns
    -------
    ndarray (n,)
        ``response.signal(sensor.direction_deg, sensor.location, sensor.quantity)``.

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.scenario import Sensor, measure
    >>> response = geardyn.simulate(geardyn.reference_system(), 0.01, settle=0.0)
    >>> measure(response, Sensor(location="pinion")).shape
    (512,)
    """
    return np.asarray(response.signal(sensor.direction_deg, sensor.location, sensor.quantity),
                      dtype=float)


def add_measurement_noise(signal: np.ndarray, noise: Noise) -> np.ndarray:
    """Step 5: ``signal`` plus seeded white noise at ``noise.snr_db``.

    Parameters
    ----------
    signal : ndarray (n,)
    noise : Noise

    Returns
    -------
    ndarray (n,)
        ``signal`` itself when the noise is not active.

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.scenario import Noise, add_measurement_noise
    >>> x = np.sin(np.linspace(0.0, 20.0, 1000))
    >>> y = add_measurement_noise(x, Noise(20.0, seed=3))
    >>> bool(abs(np.var(y - x) / np.var(x) - 0.01) < 0.002)   # 20 dB: noise power / 100
    True
    """
    if not noise.active:
        return signal
    from geardyn.signals import add_noise

    return np.asarray(add_noise(signal, noise.snr_db, noise.rng()))
