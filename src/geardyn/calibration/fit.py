r"""Model updating: fit chosen rig parameters so the simulated sensor signal meets a measured one.

The residual is the difference in dB between the line features (``geardyn.signals.line_features``)
of the simulated and the measured signal. Each evaluation simulates the rig over the period of
its mesh (one gear revolution's hunting period when the gear carries an error) after the
default settle, at the measured sampling rate, and reads the lines exactly (the record is
periodic at constant speed). The search runs on the unit cube of the parameters' scales
(``Parameter.to_unit``): a Latin-hypercube sample for a global start (the problem is
multimodal: moving a mode across a harmonic makes a level rise and fall), then
``scipy.optimize.least_squares`` (trust region reflective, bounds [0, 1]) from the best few.

Identifiability: at the optimum, the Jacobian J (dB per unit of each parameter's search range)
gives, for a feature scatter of ``sigma_db`` (1 dB by default: the repeatability of a line
level between records), the linearised standard deviation of each parameter,
sqrt(diag(sigma^2 (J^T J)^+)), and the singular values of J: a parameter whose range the data
do not narrow (std above a quarter of its range), or a near-null singular direction
(s_i < 1e-3 s_max: the features do not see that combination), is reported as not determined.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from geardyn._errors import GearDesignError
from geardyn.calibration.parameters import Parameter, Rig, get_value, set_value
from geardyn.signals.lines import LineFeatures, line_features

__all__ = ["CalibrationResult", "calibrate", "simulated_features"]

UNDETERMINED_STD = 0.25   # std in units of the search range above which a parameter is free
NULL_RATIO = 1e-3         # singular value ratio below which a direction is not seen at all


def simulated_features(rig: Rig, fs: float, *, location: str | None = None,
                       harmonics=(1, 2, 3, 4), sideband_harmonics=(1,), scenario=None,
                       revolutions: int | None = None) -> tuple[LineFeatures, np.ndarray]:
    """Line features of the rig's simulated sensor signal over one period of its lines.

    The signal comes from ``geardyn.Scenario.run``, the one pipeline: ``scenario`` (default
    ``geardyn.Scenario()``) with the rig's system and sensor direction, ``location``, ``fs``
    and a duration of whole periods put in. Its stiffness options (``model="fe"``), faults,
    sensor quantity and the sensor path of its measurement chain (sensitivity, mounted
    resonance, anti-alias filter: they scale the lines) apply. Its noise and the chain's other
    parts are left out: the speed fluctuation, tones, shaft lines, impacts and coloured noise
    are not the model's lines, and the measured side's band estimator already reads its lines
    through them.

    Parameters
    ----------
    rig : Rig
    fs : float
        Sampling rate [Hz].
    location : str, optional
        Sensor location (``Sensor.location``); None: the scenario's (default ``"housing"``).
    harmonics, sideband_harmonics
        As in :func:`line_features`.
    scenario : Scenario, optional
        The rest of the simulation (the rig's config: ``SimulationConfig.scenario()``).
    revolutions : int, optional
        Pinion revolutions simulated; default the hunting period z_g / gcd(z_p, z_g) (a whole
        gear revolution, so that both shafts' sidebands fall on the record's DFT bins).

    Returns
    -------
    (LineFeatures, ndarray)
        The features (``"exact"`` estimator) and the simulated signal.

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.calibration import Rig, simulated_features
    >>> rig = Rig(geardyn.reference_system(errors=geardyn.GearErrors(pinion_runout=2e-6)))
    >>> feats, x = simulated_features(rig, 51200.0)   # doctest: +SKIP
    >>> feats.as_dict()["h1-fp"]                       # doctest: +SKIP
    """
    from geardyn.scenario import Scenario

    system = rig.system
    pair = system.pair
    z_p, z_g = pair.pinion.teeth, pair.gear.teeth
    if revolutions is None:
        # the gear's sidebands need a whole gear revolution: the hunting period
        revolutions = z_g // math.gcd(z_p, z_g)
    base = Scenario() if scenario is None else scenario
    x = _calibration_scenario(rig, fs, location, revolutions / system.pinion_rotation_hz,
                              base).run().signal
    feats = line_features(x, fs, system.mesh_frequency_hz, (z_p, z_g), harmonics=harmonics,
                          sideband_harmonics=sideband_harmonics, method="exact")
    return feats, x


def _calibration_scenario(rig: Rig, fs: float, location: str | None, duration: float,
                          base: Any) -> Any:
    """``base`` with the rig, sensor location, sampling and duration put in, no noise, and of
    its chain the sensor path only (see :func:`simulated_features`)."""
    from geardyn.measurement.chain import MeasurementChain
    from geardyn.scenario import Noise, Scenario

    if not isinstance(base, Scenario):
        raise GearDesignError(f"scenario must be a geardyn.Scenario (the rig's config: "
                              f"SimulationConfig.scenario()) or None; got "
                              f"{type(base).__name__}")
    sensor = dataclasses.replace(base.sensor, direction_deg=rig.sensor_direction_deg,
                                 **({} if location is None else {"location": location}))
    chain = None
    if base.chain is not None and base.chain.sensor is not None:
        chain = MeasurementChain(sensor=base.chain.sensor)
    return base.replace(system=rig.system, sensor=sensor, fs=fs, duration=duration,
                        noise=Noise(None, base.noise.seed), chain=chain)


@dataclass(frozen=True)
class CalibrationResult:
    """What ``calibrate`` found.

    Attributes
    ----------
    parameters : tuple of Parameter
    initial, fitted : ndarray
        Parameter values before and after [SI units].
    rig : Rig
        The fitted rig (system and sensor direction).
    measured, before, after : LineFeatures
        Measured features and the simulated ones at the start and at the optimum.
    std_unit : ndarray
        Linearised standard deviation of each parameter in units of its search range.
    singular_values : ndarray
        Of the Jacobian (dB per unit range), descending.
    null_directions : list of dict
        The near-null right singular vectors: {parameter name: weight}.
    determined : ndarray of bool
    evaluations : int
        Simulations run.
    wall_time : float
        [s].
    weights : ndarray
        The weight of each feature's residual.

    Examples
    --------
    From :func:`calibrate` (its example makes one):

    >>> result.table()                  # doctest: +SKIP
    >>> print(result.identifiability())  # doctest: +SKIP
    """

    parameters: tuple
    initial: np.ndarray
    fitted: np.ndarray
    rig: Rig
    measured: LineFeatures
    before: LineFeatures
    after: LineFeatures
    std_unit: np.ndarray
    singular_values: np.ndarray
    null_directions: list
    determined: np.ndarray
    evaluations: int
    wall_time: float
    weights: np.ndarray | None = field(repr=False, default=None)

    @property
    def residual_before(self) -> np.ndarray:
        """Simulated minus measured feature levels before the fit [dB]."""
        return self.before.values_db - self.measured.values_db

    @property
    def residual_after(self) -> np.ndarray:
        """... and after [dB]."""
        return self.after.values_db - self.measured.values_db

    def value_interval(self, i: int) -> tuple[float, float]:
        """The fitted value -+ one linearised standard deviation.

        Parameters
        ----------
        i : int
            Index of the parameter.

        Returns
        -------
        (float, float)
            Clipped to the bounds, on the parameter's own (log or linear) scale.
        """
        p = self.parameters[i]
        u = p.to_unit(self.fitted[i])
        s = self.std_unit[i]
        return p.from_unit(u - s), p.from_unit(u + s)

    def identifiability(self) -> str:
        """A plain statement: which parameters the data determine, and which they do not.

        Returns
        -------
        str
            One line per parameter, the singular values, the unseen combinations.
        """
        lines = []
        for i, p in enumerate(self.parameters):
            low, high = self.value_interval(i)
            state = "determined" if self.determined[i] else "NOT determined by these features"
            u = p.to_unit(self.fitted[i])
            if u < 1e-3 or u > 1 - 1e-3:
                state += (f"; at its {'lower' if u < 0.5 else 'upper'} bound (the data would "
                          "move it beyond)")
            lines.append(f"{p.name} = {self.fitted[i]:.4g} (1-sigma {low:.4g} .. {high:.4g}, "
                         f"{self.std_unit[i]:.2f} of its range): {state}")
        s = self.singular_values
        lines.append("singular values of the Jacobian [dB per range]: "
                     + ", ".join(f"{abs(v):.3g}" for v in s))
        for d in self.null_directions:
            combo = " + ".join(f"{w:+.2f} {name}" for name, w in d.items() if abs(w) > 0.2)
            lines.append(f"the features do not see the combination {combo}")
        return "\n".join(lines)

    def table(self):
        """Per-feature levels and residuals before and after.

        Returns
        -------
        pandas.DataFrame
            Indexed by feature.
        """
        import pandas as pd

        return pd.DataFrame({"measured_db": self.measured.values_db,
                             "before_db": self.before.values_db,
                             "after_db": self.after.values_db,
                             "residual_before_db": self.residual_before,
                             "residual_after_db": self.residual_after},
                            index=pd.Index(self.measured.names, name="feature"))


def _progress(total: int, enabled: bool):
    if not enabled:
        return None
    try:
        from tqdm import tqdm  # type: ignore[import-untyped]
    except ImportError:  # pragma: no cover - tqdm is a dependency
        return None
    return tqdm(total=total, desc="calibrate", unit="sim", leave=False)


def calibrate(measured: Any, rig: Rig, parameters, *, fs: float | None = None,
              location: str | None = None, harmonics=(1, 2, 3, 4), sideband_harmonics=(1,),
              weights: dict | None = None, samples: int = 40, starts: int = 2,
              max_evaluations: int = 80, generations: int = 15, sigma_db: float = 1.0,
              seed: int = 0, progress: bool = True, scenario=None) -> CalibrationResult:
    """Fit ``parameters`` of ``rig`` so that its simulated features meet the measured ones.

    Parameters
    ----------
    measured : LineFeatures or array_like
        The measured features, or the measured signal (then ``fs`` is needed; its mean mesh
        frequency is estimated near the rig's nominal one and the ``"band"`` estimator used).
    rig : Rig or GearSystem
        The starting rig (its values are the "before").
    parameters : sequence of Parameter
        What to fit, with bounds.
    fs : float, optional
        Sampling rate of the measured signal, and of the simulations [Hz].
    location : str, optional
        Sensor location of the simulation (``Sensor.location``); None: the scenario's.
    harmonics, sideband_harmonics
        Features (``line_features``); they must match ``measured`` if features are given.
    weights : dict, optional
        ``{feature name: weight}`` (default 1 each) on the dB residuals.
    samples : int
        Latin-hypercube points of the global start (0: start from the rig's values only).
    generations : int
        Generations of differential evolution run on that population (0: the sample only);
        each costs ``samples`` simulations.
    starts : int
        Local least-squares runs from the best points (the rig's own values always compete).
    max_evaluations : int
        Simulations at most per local run.
    sigma_db : float
        Feature scatter assumed by the identifiability statement [dB].
    seed : int
        Seed of the Latin hypercube.
    progress : bool
        A progress bar (tqdm) on stderr.
    scenario : Scenario, optional
        The rest of every simulation (:func:`simulated_features`): the rig's config as
        ``SimulationConfig.scenario()``, so that its stiffness model, faults, sensor quantity
        and sensor path apply; default ``geardyn.Scenario()``.

    Returns
    -------
    CalibrationResult

    Examples
    --------
    >>> import geardyn
    >>> from geardyn.calibration import Parameter, Rig, calibrate, simulated_features
    >>> truth = Rig(geardyn.reference_system(errors=geardyn.GearErrors(pinion_runout=3e-6)))
    >>> measured, _ = simulated_features(truth, 51200.0)            # doctest: +SKIP
    >>> start = Rig(geardyn.reference_system(errors=geardyn.GearErrors(pinion_runout=1e-6)))
    >>> result = calibrate(measured, start, [Parameter("errors.pinion_runout", 0.0, 1e-5)],
    ...                    fs=51200.0, samples=4, generations=0)   # doctest: +SKIP
    >>> print(result.identifiability())                              # doctest: +SKIP
    """
    import scipy.optimize
    from scipy.stats import qmc

    from geardyn.dynamics.model import GearSystem

    start_time = time.perf_counter()
    if isinstance(rig, GearSystem):
        rig = Rig(rig)
    parameters = tuple(parameters)
    if not parameters:
        raise GearDesignError("parameters must name at least one Parameter to fit; got none")
    for p in parameters:
        if not isinstance(p, Parameter):
            raise GearDesignError(f"parameters must be geardyn.calibration.Parameter; got "
                                  f"{type(p).__name__}")
    system = rig.system
    pair = system.pair
    teeth = (pair.pinion.teeth, pair.gear.teeth)
    if isinstance(measured, LineFeatures):
        target = measured
        if fs is None:
            raise GearDesignError("fs (the sampling rate of the simulations) is required; got "
                                  "None")
    else:
        if fs is None:
            raise GearDesignError("fs is required with a measured signal; got None")
        from geardyn.signals.lines import estimate_mesh_frequency

        f_m = estimate_mesh_frequency(measured, fs, system.mesh_frequency_hz)
        target = line_features(measured, fs, f_m, teeth, harmonics=harmonics,
                               sideband_harmonics=sideband_harmonics, method="band")
    w = np.ones(target.names.__len__())
    for name, value in (weights or {}).items():
        if name not in target.names:
            raise GearDesignError(f"weights: unknown feature {name!r}; features are "
                                  f"{', '.join(target.names)}")
        w[target.names.index(name)] = float(value)
    initial = np.array([get_value(rig, p.name) for p in parameters])
    for p, v in zip(parameters, initial, strict=True):
        if not (p.low <= v <= p.high):
            raise GearDesignError(f"{p.name}: the rig's value {v!r} lies outside the bounds "
                                  f"[{p.low!r}, {p.high!r}]")
    u0 = np.array([p.to_unit(v) for p, v in zip(parameters, initial, strict=True)])
    # the scenario's stiffness record is computed once: Scenario caches it per pair, faults
    # and options, none of which a calibration parameter changes
    options = {"location": location, "harmonics": harmonics,
               "sideband_harmonics": sideband_harmonics, "scenario": scenario}
    count = [0]
    bar = _progress(samples * (1 + generations) + (starts + 1) * max_evaluations, progress)

    def rig_at(u):
        out = rig
        for p, ui in zip(parameters, u, strict=True):
            out = set_value(out, p.name, p.from_unit(ui))
        return out

    def residual(u):
        count[0] += 1
        if bar is not None:
            bar.update(1)
        feats, _ = simulated_features(rig_at(u), fs, **options)
        return w * (feats.values_db - target.values_db)

    before = simulated_features(rig, fs, **options)[0]
    candidates = [(float(np.sum((w * (before.values_db - target.values_db)) ** 2)), u0)]
    if samples > 0 and generations > 0:
        # differential evolution from a Latin-hypercube population: every trial point is a
        # candidate for the local runs (the population's best after each generation)
        population = qmc.LatinHypercube(d=len(parameters), seed=seed).random(samples)

        def cost(u):
            r = residual(u)
            value = float(np.sum(r * r))
            candidates.append((value, np.array(u)))
            return value

        scipy.optimize.differential_evolution(
            cost, [(0.0, 1.0)] * len(parameters), init=population, maxiter=generations,
            polish=False, seed=seed, tol=0.0, updating="immediate")
    elif samples > 0:
        points = qmc.LatinHypercube(d=len(parameters), seed=seed).random(samples)
        for u in points:
            r = residual(u)
            candidates.append((float(np.sum(r * r)), u))
    candidates.sort(key=lambda c: c[0])
    best: Any = None
    for _, u_start in candidates[: max(1, starts)]:
        fit = scipy.optimize.least_squares(residual, u_start, bounds=(0.0, 1.0),
                                           diff_step=1e-2, x_scale=1.0,
                                           max_nfev=max_evaluations, xtol=1e-4, ftol=1e-6)
        if best is None or fit.cost < best.cost:
            best = fit
    if best.status == 0:  # stopped by max_evaluations: carry on from the best point once
        fit = scipy.optimize.least_squares(residual, best.x, bounds=(0.0, 1.0),
                                           diff_step=1e-2, x_scale=1.0,
                                           max_nfev=max_evaluations, xtol=1e-4, ftol=1e-6)
        if fit.cost <= best.cost:
            best = fit
    if bar is not None:
        bar.close()
    fitted_rig = rig_at(best.x)
    after = simulated_features(fitted_rig, fs, **options)[0]
    jac = best.jac / w[:, None]  # dB per unit range, without the weights
    std, singular, null, determined = _identifiability(jac, sigma_db, parameters, best.x)
    fitted = np.array([p.from_unit(u) for p, u in zip(parameters, best.x, strict=True)])
    return CalibrationResult(parameters, initial, fitted, fitted_rig, target, before, after,
                             std, singular, null, determined, count[0] + 2,
                             time.perf_counter() - start_time, w)


def _identifiability(jac, sigma_db, parameters, u):
    # all n right singular vectors (fewer features than parameters leaves a null space that
    # the economy SVD would not return); the missing singular values are 0
    _, s, vt = np.linalg.svd(jac, full_matrices=True)
    s = np.concatenate([s, np.zeros(vt.shape[0] - s.size)])
    keep = s > NULL_RATIO * max(s[0], 1e-300)
    inv = np.where(keep, 1.0 / np.where(keep, s, 1.0) ** 2, 0.0)
    cov = (vt.T * inv) @ vt * sigma_db**2
    std = np.sqrt(np.maximum(np.diag(cov), 0.0))
    null = []
    for i in np.flatnonzero(~keep):
        null.append({p.name: float(vt[i, j]) for j, p in enumerate(parameters)})
    # a parameter in a null direction has an unbounded std: the pseudo-inverse hides it
    in_null = np.zeros(len(parameters), dtype=bool)
    for i in np.flatnonzero(~keep):
        in_null |= np.abs(vt[i]) > 0.2
    std = np.where(in_null, np.inf, std)
    determined = std < UNDETERMINED_STD
    return std, s, null, determined
