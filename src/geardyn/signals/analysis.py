"""The analysis a gear diagnostician runs on one signal (:func:`analyze_signal`).

Spectrum, mesh harmonics and their shaft-order sidebands, time-synchronous average, condition
indicators and how impulsive the signal is once per revolution, in one frozen
:class:`SignalAnalysis`. Generic: which harmonics and sideband orders are read and what counts
as a comb line are parameters with the usual defaults; verdicts on the numbers (the seed
paper's claims, :mod:`geardyn.study`) are not made here.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from geardyn._errors import GearDesignError

__all__ = ["COMB_RELATIVE", "HARMONICS", "ORDERS", "SignalAnalysis", "analyze_signal",
           "mesh_harmonics"]

#: Mesh harmonics analysed by default.
HARMONICS = (1, 2, 3, 4, 5)
#: Shaft orders of the sidebands read around each mesh harmonic by default (+-1..6).
ORDERS = tuple(range(1, 7))
#: A shaft-order line counts as a comb line at this fraction of the largest mesh harmonic.
COMB_RELATIVE = 0.1


def mesh_harmonics(fs: float, mesh_hz: float, shaft_hz: float, teeth: int | None = None, *,
                   harmonics: Sequence[int] = HARMONICS, orders: Sequence[int] = ORDERS,
                   ) -> tuple[tuple[int, ...], str]:
    """The mesh harmonics analysed at a rate: those whose sidebands stay below Nyquist.

    The harmonics of ``harmonics`` whose sidebands up to the last of ``orders`` stay below
    fs/2, and a note saying which limit cut the others. When even the first does not fit, the
    message names both possible causes: a rate too low, or a tooth count / speed that
    misplaces the mesh.

    Parameters
    ----------
    fs : float
        Sampling rate [Hz].
    mesh_hz, shaft_hz : float
        Mesh and shaft frequency [Hz].
    teeth : int, optional
        Tooth count, named in the message.
    harmonics : sequence of int
        The mesh harmonics wanted, in increasing order (default ``HARMONICS``, 1..5).
    orders : sequence of int
        The shaft orders of their sidebands, in increasing order (default ``ORDERS``,
        1..6).

    Returns
    -------
    (harmonics, note) : (tuple of int, str)
        The harmonics to analyse and the reason fewer than all (``""`` when none was cut).

    Examples
    --------
    >>> from geardyn.signals import mesh_harmonics
    >>> mesh_harmonics(6400.0, 690.0, 30.0)[0]
    (1, 2, 3, 4)
    >>> mesh_harmonics(51200.0, 690.0, 30.0)
    ((1, 2, 3, 4, 5), '')
    >>> mesh_harmonics(51200.0, 690.0, 30.0, harmonics=(1, 2), orders=(1, 2, 3))
    ((1, 2), '')
    """
    harmonics, orders = tuple(harmonics), tuple(orders)
    nyquist = fs / 2.0
    top = orders[-1] * shaft_hz
    fit = tuple(h for h in harmonics if h * mesh_hz + top < nyquist)
    if not fit:
        teeth_text = f"{teeth} teeth x {shaft_hz:.6g} Hz = " if teeth else ""
        raise GearDesignError(
            f"the mesh frequency ({teeth_text}{mesh_hz:.6g} Hz) plus {orders[-1]} shaft-order "
            f"sidebands ({mesh_hz + top:.6g} Hz) is above the Nyquist frequency fs/2 = "
            f"{nyquist:g} Hz: check the tooth count (--teeth) and the speed (--shaft-hz) -- a "
            "wrong one misplaces the mesh -- or record at a higher rate"
        )
    if len(fit) == len(harmonics):
        return fit, ""
    cut = harmonics[len(fit)]  # the first one left out (harmonics increase)
    return fit, (
        f"mesh harmonics {fit[0]}..{fit[-1]} analysed: harmonic {cut} "
        f"({cut * mesh_hz:.6g} Hz) + {orders[-1]} sidebands ({cut * mesh_hz + top:.6g} Hz) would "
        f"pass the Nyquist frequency {nyquist:g} Hz of fs = {fs:g} Hz"
    )


@dataclass(frozen=True, eq=False)
class SignalAnalysis:
    """What :func:`analyze_signal` computes from one signal (``geardyn analyze``, the seed study).

    Built by :func:`analyze_signal`; every array over harmonics follows ``harmonics``.

    Attributes
    ----------
    fs, shaft_hz, mesh_hz : float
        Sampling rate, shaft (sideband spacing) and mesh frequency [Hz].
    spectrum : geardyn.signals.Spectrum
        Hann spectrum of the whole record (for plots).
    sidebands : geardyn.signals.SidebandTable
        The mesh harmonics ``harmonics`` and their shaft-order sidebands (flat-top).
    harmonic_amplitude : ndarray, shape (n_harmonics,)
        Amplitude of each mesh harmonic.
    sideband_energy : ndarray, shape (n_harmonics,)
        Sum of the squared sideband amplitudes around each harmonic, in the spectrum of the
        whole record [unit^2].
    sync_sideband_energy : ndarray, shape (n_harmonics,)
        The same on the TSA's order spectrum (orders h z +- the sideband orders): only what is
        synchronous with the shaft, so non-synchronous lines and noise do not count [unit^2].
        The one a diagnostician compares across records.
    mesh_power_fraction : float
        Share of the spectral power (DC excluded) within +-2 bins of the mesh harmonics.
    comb_lines : int
        Number of shaft-order lines (not mesh harmonics) up to the last analysed harmonic that
        reach ``comb_relative`` of the largest mesh harmonic (:func:`analyze_signal`).
    tsa : object
        The time-synchronous average (``geardyn.signals.tsa``) over shaft revolutions.
    indicators : dict
        Condition indicators (``geardyn.signals.indicators``) by name.
    residual_peak_angle : float
        Shaft angle of the largest absolute TSA residual [rad], 0 = start of a revolution.
    periodic_fraction : float
        Share of revolutions whose largest event starts (first sample at half the revolution's
        largest absolute value) within one mesh period of the median onset angle: 1 for one
        impact per revolution at a fixed angle. A deterministic periodic signal repeats every
        revolution, so this alone does not make an impact: see ``dominance``.
    dominance : float
        Median over revolutions of the largest absolute value over the largest one farther than
        a quarter revolution from it: about 1 when every mesh looks alike, >> 1 for one shock
        per revolution.
    residual_dominance : float
        The same on the TSA residual: how much the largest residual event stands out.
    rms, peak : float
        Of the whole signal.
    harmonics : tuple of int
        The mesh harmonics analysed (those asked for whose sidebands stay below Nyquist, see
        :func:`mesh_harmonics`); the per-harmonic arrays follow it.
    notes : tuple of str
        What limited the analysis (harmonics cut by the rate...), for the user.

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.signals import analyze_signal
    >>> fs, f_shaft, z = 12800.0, 30.0, 23
    >>> t = np.arange(int(fs)) / fs            # 1 s: 30 shaft revolutions
    >>> x = np.cos(2 * np.pi * z * f_shaft * t) * (1 + 0.2 * np.cos(2 * np.pi * f_shaft * t))
    >>> a = analyze_signal(x, fs, f_shaft, z)
    >>> a.harmonics, round(a.mesh_hz, 6)
    ((1, 2, 3, 4, 5), 690.0)
    >>> round(float(a.harmonic_amplitude[0]), 3)  # the carrier, amplitude 1
    1.0
    >>> round(a.total_sideband_energy, 4)      # two lines of 0.2 / 2: 2 x 0.1^2
    0.02
    >>> sorted(a.summary())[:3]
    ['comb_lines', 'crest_factor', 'dominance']
    """

    fs: float
    shaft_hz: float
    mesh_hz: float
    spectrum: Any
    sidebands: Any
    harmonic_amplitude: np.ndarray
    sideband_energy: np.ndarray
    sync_sideband_energy: np.ndarray
    mesh_power_fraction: float
    comb_lines: int
    tsa: Any
    indicators: Mapping[str, float]
    residual_peak_angle: float
    periodic_fraction: float
    dominance: float
    residual_dominance: float
    rms: float
    peak: float
    harmonics: tuple[int, ...] = HARMONICS
    notes: tuple[str, ...] = ()

    @property
    def total_sideband_energy(self) -> float:
        """Synchronous (TSA) sideband energy summed over the analysed harmonics [unit^2]."""
        return float(np.sum(self.sync_sideband_energy))

    @property
    def residual_kurtosis(self) -> float:
        """Kurtosis of the TSA residual (NA4 of one record)."""
        return float(self.indicators["na4"])

    def summary(self) -> dict[str, float]:
        """The numbers of one row of an indicators table.

        Returns
        -------
        dict of str to float
            rms, peak, the indicators, the synchronous sideband energy (total and per
            harmonic, ``sideband_energy_tsa_h<h>``), the spectrum's, dominance, residual
            dominance, mesh power fraction and comb lines.
        """
        row = {"rms": self.rms, "peak": self.peak}
        row.update({k: float(v) for k, v in self.indicators.items()})
        row["sideband_energy_tsa"] = self.total_sideband_energy
        for h, e in zip(self.harmonics, self.sync_sideband_energy, strict=True):
            row[f"sideband_energy_tsa_h{h}"] = float(e)
        row["sideband_energy_spectrum"] = float(np.sum(self.sideband_energy))
        row["dominance"] = self.dominance
        row["residual_dominance"] = self.residual_dominance
        row["mesh_power_fraction"] = self.mesh_power_fraction
        row["comb_lines"] = self.comb_lines
        return row


def _dominance(rows: np.ndarray) -> float:
    """Median over rows (revolutions) of max / max farther than a quarter revolution from it."""
    n = rows.shape[1]
    peak_at = np.argmax(rows, axis=1)
    lag = np.abs((np.arange(n)[None, :] - peak_at[:, None] + n / 2) % n - n / 2)
    far = np.where(lag > n / 4, rows, 0.0).max(axis=1)
    return float(np.median(rows.max(axis=1) / np.maximum(far, np.finfo(float).tiny)))


def analyze_signal(values: ArrayLike, fs: float, shaft_hz: float | None, teeth: int, *,
                   time_start: float = 0.0, tacho: ArrayLike | None = None,
                   pulses: ArrayLike | None = None, harmonics: Sequence[int] = HARMONICS,
                   orders: Sequence[int] = ORDERS,
                   comb_relative: float = COMB_RELATIVE) -> SignalAnalysis:
    """Spectrum, sidebands, TSA, indicators and impact periodicity of one signal.

    Parameters
    ----------
    values : array_like, shape (n,)
        The signal (e.g. housing acceleration [m/s^2]).
    fs : float
        Sampling rate [Hz].
    shaft_hz : float or None
        Rotation frequency of the shaft of interest [Hz] (pinion: 30 Hz on the reference rig);
        None with ``tacho`` = its mean speed.
    teeth : int
        Teeth of the gear on that shaft (mesh frequency = teeth x shaft_hz).
    time_start : float
        Time of the first sample [s]. Without a tacho the shaft is taken at angle 0 at t = 0
        (constant speed), so the record is trimmed to start on a whole revolution.
    tacho : array_like, optional
        Once-per-revolution pulse signal sampled with ``values`` (e.g. a key-phasor): the TSA
        then follows the measured speed and its angle 0 is the pulse's rising edge.
    pulses : array_like, optional
        Or the once-per-revolution times themselves [s from the first sample], e.g.
        ``geardyn.signals.estimate_speed(...).pulses`` (computed order tracking).
    harmonics : sequence of int
        The mesh harmonics to analyse (default ``HARMONICS``, 1..5); those whose sidebands
        would pass Nyquist are left out, with a note (:func:`mesh_harmonics`).
    orders : sequence of int
        The shaft orders of the sidebands read around each harmonic (default ``ORDERS``,
        1..6).
    comb_relative : float
        A shaft-order line counts in ``comb_lines`` when it reaches this fraction of the
        largest mesh harmonic (default ``COMB_RELATIVE``, 0.1).

    Returns
    -------
    SignalAnalysis
        Spectrum, sideband table, TSA, indicators and the periodicity figures.

    Raises
    ------
    GearDesignError
        Fewer than 2 shaft revolutions after the first revolution boundary, a rate too low for
        the first harmonic's sidebands, or a bad argument.

    Examples
    --------
    A once-per-revolution pulse on a mesh tone: its TSA residual peaks at the pulse's angle and
    stands out from the rest of the revolution.

    >>> import numpy as np
    >>> from geardyn.signals import analyze_signal
    >>> fs, f_shaft, z = 12800.0, 30.0, 23
    >>> t = np.arange(int(fs)) / fs
    >>> phase = (t * f_shaft - 0.25 + 0.5) % 1.0 - 0.5       # revolutions from 90 deg
    >>> x = np.cos(2 * np.pi * z * f_shaft * t) + 3 * np.exp(-0.5 * (phase / 0.005) ** 2)
    >>> a = analyze_signal(x, fs, f_shaft, z)
    >>> round(float(np.degrees(a.residual_peak_angle)))
    90
    >>> a.periodic_fraction, a.dominance > 2
    (1.0, True)
    """
    from geardyn import signals
    from geardyn._validate import require_int, require_positive

    fs = require_positive("fs", fs)
    teeth = require_int("teeth", teeth, 1, None)
    values = np.asarray(values, dtype=float)
    if tacho is not None and pulses is not None:
        raise GearDesignError("give tacho (a pulse signal) or pulses (pulse times), not both")
    if tacho is not None:
        pulses = signals.pulse_times(np.asarray(tacho, dtype=float), fs)
    if pulses is not None:
        pulses = np.asarray(pulses, dtype=float)
        if shaft_hz is None:  # the mean speed over the whole revolutions seen
            shaft_hz = (pulses.size - 1) / (pulses[-1] - pulses[0])
    shaft_hz = require_positive("shaft_hz", shaft_hz)
    mesh_hz = teeth * shaft_hz
    if pulses is None:
        # Start on a revolution boundary, so that TSA angles are shaft angles.
        start_rev = np.ceil(time_start * shaft_hz - 1e-9) / shaft_hz
        skip = int(round((start_rev - time_start) * fs))
    else:
        skip = int(np.floor(pulses[0] * fs))  # the first pulse at t in [0, 1/fs)
        pulses = pulses - skip / fs
    x = values[skip:]
    n_rev = int(np.floor(x.size * shaft_hz / fs + 1e-9)) if pulses is None else pulses.size - 1
    if n_rev < 2:
        raise GearDesignError(
            f"signal must cover at least 2 shaft revolutions ({2 / shaft_hz:.4g} s) after the "
            f"first revolution boundary; got {x.size / fs:.4g} s"
        )

    orders = tuple(orders)
    harmonics, limit = mesh_harmonics(fs, mesh_hz, shaft_hz, teeth, harmonics=harmonics,
                                      orders=orders)
    spec = signals.spectrum(x, fs, "hann")
    table = signals.sidebands(x, fs, mesh_hz, shaft_hz, harmonics=harmonics, orders=orders)
    per = table.amplitude.reshape(len(harmonics), 2 * len(orders) + 1)
    harmonic_amp = per[:, len(orders)].copy()
    side = np.delete(per, len(orders), axis=1)
    sideband_energy = np.sum(side**2, axis=1)

    # Power share of the mesh harmonics up to Nyquist (+-2 bins holds a Hann line).
    power = spec.amplitude[1:] ** 2
    freqs = spec.frequency_hz[1:]
    k = np.rint(freqs / mesh_hz)
    near = (k >= 1) & (np.abs(freqs - k * mesh_hz) <= 2.0 * spec.resolution_hz + 1e-9)
    mesh_fraction = float(power[near].sum() / power.sum()) if power.sum() > 0 else 0.0

    # Shaft-order comb up to the last analysed harmonic, mesh harmonics excluded.
    n_lines = int((harmonics[-1] * mesh_hz + orders[-1] * shaft_hz) // shaft_hz)
    orders_all = np.arange(1, n_lines + 1)
    orders_all = orders_all[orders_all % teeth != 0]
    _, line_amp = table.spectrum.peak(orders_all * shaft_hz, table.tolerance_hz)
    comb = int(np.sum(line_amp >= comb_relative * harmonic_amp.max()))

    if pulses is None:
        sync = signals.tsa(x, fs, shaft_hz, teeth=teeth)  # all whole revolutions
    else:
        sync = signals.tsa(x, fs, tacho=pulses[pulses <= (x.size - 1) / fs], teeth=teeth)
    residual = np.asarray(sync.residual)
    angle = 2 * np.pi * np.argmax(np.abs(residual)) / residual.size
    residual_dominance = _dominance(np.abs(residual)[None, :])
    inds = signals.indicators(sync, ser_harmonics=harmonics).as_dict()
    order_amp = sync.order_amplitudes()
    side_orders = np.array([[h * teeth + sgn * o for sgn in (-1, 1) for o in orders]
                            for h in harmonics])
    if side_orders.max() >= order_amp.size:
        raise GearDesignError(
            f"the TSA resolves orders up to {order_amp.size - 1}; harmonic {harmonics[-1]} "
            f"+ {orders[-1]} sidebands needs {side_orders.max()}: raise fs"
        )
    sync_energy = np.sum(order_amp[side_orders] ** 2, axis=1)

    # Once-per-revolution events: in each revolution, the onset of its largest event (first
    # sample reaching half the revolution's max |x|). The onset, not the max: after a shock
    # the structure rings for several mesh periods and the largest sample wanders among them.
    per_rev = int(round(fs / shaft_hz))
    usable = np.abs(x[: (x.size // per_rev) * per_rev].reshape(-1, per_rev))
    onset = np.argmax(usable >= 0.5 * usable.max(axis=1, keepdims=True), axis=1)
    mesh_samples = per_rev / teeth
    centre = np.median(onset)
    dist = np.abs((onset - centre + per_rev / 2) % per_rev - per_rev / 2)
    periodic = float(np.mean(dist <= mesh_samples))
    dominance = _dominance(usable)

    return SignalAnalysis(
        fs=fs, shaft_hz=shaft_hz, mesh_hz=mesh_hz, spectrum=spec, sidebands=table,
        harmonic_amplitude=harmonic_amp, sideband_energy=sideband_energy,
        sync_sideband_energy=sync_energy, mesh_power_fraction=mesh_fraction, comb_lines=comb,
        tsa=sync, indicators=inds,
        residual_peak_angle=float(angle), periodic_fraction=periodic, dominance=dominance,
        residual_dominance=residual_dominance,
        rms=float(np.sqrt(np.mean(x**2))), peak=float(np.max(np.abs(x))),
        harmonics=harmonics, notes=(limit,) if limit else (),
    )
