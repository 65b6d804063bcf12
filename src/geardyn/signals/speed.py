r"""Shaft speed from the vibration itself: computed order tracking without a tachometer.

- :func:`estimate_speed`: the instantaneous shaft speed from the phase of one mesh harmonic
  (band-pass around it, analytic signal, unwrapped phase), and synthetic once-per-revolution
  pulse times for :func:`geardyn.signals.tsa` (``tacho=``).
- :func:`mesh_from_spectrum`: the shaft speed from the spectrum when only the tooth count is
  known (which line is the mesh, scored on its harmonics and shaft-order sidebands).
- :func:`check_speed`: whether a given speed puts the mesh line where the spectrum has it, and
  how much of the line a constant-speed TSA at that speed keeps.

Why the phase of the mesh: the mesh frequency is z times the shaft speed, so its phase
:math:`\varphi(t) = 2\pi h z \theta(t)` carries the shaft angle :math:`\theta` (in revolutions)
with a z-fold gain, and a band around :math:`h f_m` narrower than the sideband spacing keeps the
carrier and the slow speed changes only (Bonnardot, El Badaoui, Randall, Daniere & Guillet,
"Use of the acceleration signal of a gearbox in order to perform angular resampling (with
limited speed fluctuation)", Mech. Syst. Signal Process. 19(4), 2005, pp. 766-785; Randall,
Vibration-based Condition Monitoring, Wiley 2011, section 5.2). The angle origin of the pulses is
a phase zero of the mesh, not a mark on the shaft.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from geardyn._errors import GearDesignError, GearDesignWarning
from geardyn._validate import require_int, require_positive
from geardyn.signals._checks import as_signal, freeze, require_fs
from geardyn.signals.spectrum import Spectrum, spectrum

__all__ = ["SpeedCheck", "SpeedEstimate", "check_speed", "estimate_speed", "line_amplitude",
           "mesh_from_spectrum"]

_SEARCH = 0.05  # a given speed is searched for within +-5 %: drift, slip, a rounded rpm
# A line counts when it stands this far above the local median floor: the largest of the ~1000
# bins of a +-5 % window of pure noise stands ~10 dB above their median (Rayleigh: 3.7 / 1.18).
_MIN_PROMINENCE_DB = 15.0


@dataclass(frozen=True, eq=False)
class SpeedEstimate:
    """Instantaneous shaft speed estimated from a mesh harmonic's phase.

    Attributes
    ----------
    time : ndarray, shape (m,)
        Times where the estimate is valid [s] (the band-pass's edge transients cut off).
    shaft_hz : ndarray, shape (m,)
        Instantaneous shaft frequency at ``time`` [Hz].
    pulses : ndarray, shape (R + 1,)
        Times of whole shaft revolutions [s]: a synthetic once-per-revolution tacho.
    mean_hz : float
        Mean shaft frequency over the pulses, R / (pulses[-1] - pulses[0]) [Hz].
    teeth, harmonic : int
        Tooth count on that shaft and the mesh harmonic followed.
    carrier_hz : float
        Frequency of that harmonic's line in the spectrum [Hz] (the band centre).
    band_hz : (float, float)
        Pass band used [Hz].
    weak_fraction : float
        Share of the valid samples where the band's envelope is below 10 % of its median: where
        the phase (hence the angle) is unreliable. ~0 for a clean mesh line.
    source : str
        How the starting speed was obtained (given nominal, or the spectrum).

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn import signals
    >>> t = np.arange(2 * 25600) / 25600.0
    >>> est = signals.estimate_speed(np.cos(2 * np.pi * 23 * 30.0 * t), 25600.0, teeth=23)
    >>> est.revolutions, round(est.mean_hz, 4), round(est.mesh_hz, 2)
    (42, 30.0, 690.0)
    """

    time: np.ndarray
    shaft_hz: np.ndarray
    pulses: np.ndarray
    mean_hz: float
    teeth: int
    harmonic: int
    carrier_hz: float
    band_hz: tuple[float, float]
    weak_fraction: float
    source: str

    @property
    def mesh_hz(self) -> float:
        """Mean mesh frequency z x mean_hz [Hz]."""
        return self.teeth * self.mean_hz

    @property
    def revolutions(self) -> int:
        """Whole revolutions between the first and last pulse."""
        return int(self.pulses.size - 1)

    def drift_hz(self, window_s: float = 0.1) -> tuple[float, float]:
        """Slowest and fastest shaft frequency, averaged over windows of ``window_s``.

        Parameters
        ----------
        window_s : float
            Averaging window [s] (default 0.1 s, as speed drift is usually quoted).

        Returns
        -------
        (float, float)
            Minimum and maximum of the window means [Hz].
        """
        window = require_positive("window_s", window_s)
        step = np.median(np.diff(self.time))
        n = max(1, int(round(window / step)))
        usable = (self.shaft_hz.size // n) * n
        if usable == 0:
            return float(self.shaft_hz.min()), float(self.shaft_hz.max())
        means = self.shaft_hz[:usable].reshape(-1, n).mean(axis=1)
        return float(means.min()), float(means.max())


@dataclass(frozen=True)
class SpeedCheck:
    """Where a speed puts the mesh line and where the spectrum has it.

    Attributes
    ----------
    expected_hz : float
        h z f_shaft of the speed checked [Hz].
    found_hz : float
        The largest line within +-5 % of it (interpolated between bins) [Hz].
    prominence_db : float
        That line above the local spectral floor [dB]: below 15 dB there is no mesh line near
        the expected frequency (wrong tooth count or speed).
    duration : float
        Record length [s].
    kept : float
        Predicted share of the line a constant-speed TSA at this speed keeps:
        ``abs(sinc((found - expected) * duration))`` (the line drifts by that many cycles
        against the averaging grid over the record).

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn import signals
    >>> t = np.arange(2 * 25600) / 25600.0
    >>> x = np.cos(2 * np.pi * 23 * 30.01 * t)  # the shaft really turns at 30.01 Hz
    >>> check = signals.check_speed(x, 25600.0, 30.01, 23)
    >>> round(check.found_hz, 2), round(check.kept, 3), check.ok
    (690.23, 1.0, True)
    """

    expected_hz: float
    found_hz: float
    prominence_db: float
    duration: float
    kept: float

    @property
    def ok(self) -> bool:
        """Whether the line is there and a constant-speed TSA keeps >= 90 % of it."""
        return self.prominence_db >= _MIN_PROMINENCE_DB and self.kept >= 0.9


def _floor(spec: Spectrum) -> np.ndarray:
    """Local spectral floor: the median amplitude in blocks of ~ 2 % of the band, interpolated
    (a median ignores the lines themselves)."""
    a = spec.amplitude
    block = max(16, a.size // 64)
    n_blocks = max(1, a.size // block)
    edges = np.linspace(0, a.size, n_blocks + 1).astype(int)
    centres = 0.5 * (edges[:-1] + edges[1:])
    medians = np.array([np.median(a[lo:hi]) for lo, hi in zip(edges[:-1], edges[1:],
                                                               strict=True)])
    # at most 80 dB below the largest line: a noise-free (simulated) spectrum has a floor of
    # rounding, against which every leakage side lobe would look like a line
    lowest = max(1e-4 * float(a.max(initial=0.0)), np.finfo(float).tiny)
    return np.maximum(np.interp(np.arange(a.size), centres, medians), lowest)


def _prominence_db(spec: Spectrum, floor: np.ndarray, frequency_hz, tolerance_hz: float):
    found, amp = spec.peak(frequency_hz, tolerance_hz)
    index = np.clip(np.rint(np.asarray(found) / spec.resolution_hz).astype(int), 0,
                    floor.size - 1)
    return 20.0 * np.log10(np.maximum(amp, np.finfo(float).tiny) / floor[index])


def line_amplitude(signal, fs, frequency_hz, half_band_hz) -> float:
    """Amplitude of a spectral line from the power around it, so a smeared line counts whole.

    The amplitude of the sinusoid with the power the Hann spectrum has within
    ``frequency_hz +- half_band_hz``: a line smeared over several bins by a drifting speed
    counts whole (a peak reading would not). Hann's equivalent noise bandwidth, 1.5 bins, is
    divided out: a steady sinusoid of amplitude A reads A (to the leakage outside the band).

    Parameters
    ----------
    signal : array_like, shape (n,)
        Samples, any unit.
    fs : float
        Sampling rate [Hz].
    frequency_hz : float
        Centre of the line [Hz].
    half_band_hz : float
        Half-width of the band whose power is summed [Hz]; narrower than the spacing to the
        next line (e.g. a quarter of the shaft frequency around a mesh line).

    Returns
    -------
    float
        Peak amplitude, in the signal's unit.

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn import signals
    >>> t = np.arange(25600) / 25600.0
    >>> round(signals.line_amplitude(2.0 * np.cos(2 * np.pi * 690.4 * t), 25600.0, 690.0, 5.0), 3)
    2.0
    """
    spec = spectrum(as_signal("signal", signal), require_fs(fs), "hann")
    centre = require_positive("frequency_hz", frequency_hz)
    half = require_positive("half_band_hz", half_band_hz)
    band = np.abs(spec.frequency_hz - centre) <= half
    return float(np.sqrt(np.sum(spec.amplitude[band] ** 2) / 1.5))


def _line_scores(spec: Spectrum, floor: np.ndarray, lines: np.ndarray) -> np.ndarray:
    """Prominence [dB, clipped to 0..40] of a spectral peak within one bin of each predicted
    line; 0 where the largest bin there is no local maximum (the skirt of another line)."""
    a = spec.amplitude
    k = np.clip(np.rint(lines / spec.resolution_hz).astype(int), 2, a.size - 3)
    window = k[:, None] + np.arange(-1, 2)[None, :]
    j = window[np.arange(k.size), np.argmax(a[window], axis=1)]
    peak = (a[j] >= a[j - 1]) & (a[j] >= a[j + 1])
    prominence = 20.0 * np.log10(np.maximum(a[j], np.finfo(float).tiny) / floor[j])
    return np.where(peak, np.clip(prominence, 0.0, 40.0), 0.0)


def check_speed(signal, fs, shaft_frequency_hz, teeth, *, harmonic: int = 1,
                warn: bool = True) -> SpeedCheck:
    """Check that a shaft speed puts the mesh line where the spectrum has it.

    Warns (:class:`geardyn.GearDesignWarning`, naming both frequencies) when the line is missing
    or a constant-speed TSA at this speed would keep less than 90 % of it.

    Parameters
    ----------
    signal : array_like, shape (n,)
        Vibration samples.
    fs : float
        Sampling rate [Hz].
    shaft_frequency_hz : float
        The speed to check [Hz].
    teeth : int
        Tooth count on that shaft.
    harmonic : int
        Mesh harmonic whose line is looked for (searched within +-5 % of h z f_shaft).
    warn : bool
        Issue the warning (else only return the check).

    Returns
    -------
    SpeedCheck

    Examples
    --------
    >>> import numpy as np, warnings
    >>> from geardyn import signals
    >>> t = np.arange(4 * 25600) / 25600.0
    >>> x = np.cos(2 * np.pi * 23 * 29.9 * t)  # nominal 30 Hz, really 29.9 Hz
    >>> check = signals.check_speed(x, 25600.0, 30.0, 23, warn=False)
    >>> round(check.found_hz, 1), check.ok
    (687.7, False)
    """
    x = as_signal("signal", signal, min_length=16)
    fs = require_fs(fs)
    teeth = require_int("teeth", teeth, low=1)
    harmonic = require_int("harmonic", harmonic, low=1)
    shaft = require_positive("shaft_frequency_hz", shaft_frequency_hz)
    expected = harmonic * teeth * shaft
    _below_nyquist(expected, fs, teeth, shaft, harmonic)
    spec = spectrum(x, fs, "hann")
    tolerance = max(_SEARCH * expected, 2 * spec.resolution_hz)
    tolerance = min(tolerance, fs / 2 - expected, expected)
    found, _ = spec.peak(expected, tolerance)
    found_hz = float(_refined(spec, float(found)))
    prominence = float(_prominence_db(spec, _floor(spec), found_hz, spec.resolution_hz))
    duration = x.size / fs
    kept = float(abs(np.sinc((found_hz - expected) * duration)))
    result = SpeedCheck(expected, found_hz, prominence, duration, kept)
    if warn and not result.ok:
        what = (f"no line stands out near {expected:.6g} Hz (the largest within +-5 %, at "
                f"{found_hz:.6g} Hz, is {prominence:.0f} dB above the floor): check the tooth "
                "count and the speed" if prominence < _MIN_PROMINENCE_DB else
                f"the mesh line is at {found_hz:.6g} Hz, but {teeth} teeth x {shaft:.6g} Hz put "
                f"harmonic {harmonic} at {expected:.6g} Hz ({found_hz - expected:+.3g} Hz, "
                f"{abs(found_hz - expected) * duration:.2g} cycles over the {duration:.3g} s "
                f"record): a constant-speed TSA at this speed keeps ~{100 * kept:.0f} % of "
                "the mesh line; estimate the speed from the signal or give a tacho")
        warnings.warn(what, GearDesignWarning, stacklevel=2)
    return result


def _refined(spec: Spectrum, found_hz: float) -> float:
    if spec.window in ("hann", "rectangular") and spec.nfft == spec.n_samples:
        return float(spec.peak(found_hz, spec.resolution_hz, refine=True)[0])
    return found_hz


def _below_nyquist(carrier: float, fs: float, teeth: int, shaft: float, harmonic: int):
    if not carrier < fs / 2:
        raise GearDesignError(
            f"mesh harmonic {harmonic} ({harmonic} x {teeth} teeth x {shaft:.6g} Hz = "
            f"{carrier:.6g} Hz) is above the Nyquist frequency fs/2 = {fs / 2:g} Hz: check "
            "the tooth count and the speed, choose a lower harmonic, or record at a higher rate"
        )


def mesh_from_spectrum(signal, fs, teeth, *, shaft_range_hz=(1.0, None), candidates: int = 12):
    """Shaft frequency from the spectrum when only the tooth count z is known.

    Each of the ``candidates`` largest and most prominent lines is taken in turn as mesh
    harmonic 1, 2 or 3,
    which gives a shaft frequency f; the hypothesis is scored by the mean prominence (dB above
    the local floor, clipped to [0, 40]; 0 unless a spectral peak lies within one bin of the
    Blackman-Harris spectrum) of the lines it predicts below Nyquist: mesh harmonics
    k z f (k = 1..3) and their first sidebands k z f +- f. The real mesh has both; a resonance or
    a line of another shaft has neither.

    Parameters
    ----------
    signal : array_like, shape (n,)
        Vibration samples (at least 64).
    fs : float
        Sampling rate [Hz].
    teeth : int
        Tooth count z of the gear on the shaft sought.
    shaft_range_hz : (float, float or None)
        Shaft frequencies considered [Hz]; None: up to fs / (2 z).
    candidates : int
        How many of the largest and of the most prominent lines are tried.

    Returns
    -------
    (shaft_hz, table) : (float, list of dict)
        The best shaft frequency (refined on its mesh line) and every hypothesis scored, best
        first (keys ``line_hz``, ``harmonic``, ``shaft_hz``, ``score_db``, ``amplitude``).

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn import signals
    >>> t = np.arange(25600) / 25600.0
    >>> theta = 30.0 * t  # shaft angle [rev]
    >>> x = sum(np.cos(2 * np.pi * k * theta) for k in (22, 23, 24, 46))  # mesh, sidebands, 2 f_m
    >>> x = x + 3 * np.cos(2 * np.pi * 2345.6 * t)  # a larger line without sidebands
    >>> shaft, table = signals.mesh_from_spectrum(x, 25600.0, teeth=23)
    >>> round(shaft, 3)
    30.0
    """
    x = as_signal("signal", signal, min_length=64)
    fs = require_fs(fs)
    teeth = require_int("teeth", teeth, low=1)
    low = require_positive("shaft_range_hz[0]", shaft_range_hz[0])
    high = fs / (2.0 * teeth) if shaft_range_hz[1] is None else require_positive(
        "shaft_range_hz[1]", shaft_range_hz[1])
    # Blackman-Harris (side lobes -92 dB, main lobe +-4 bins): beyond its main lobe a line
    # leaks below the 80 dB floor cap, so only real lines score
    spec = spectrum(x, fs, "blackmanharris")
    floor = _floor(spec)
    prominence = 20.0 * np.log10(np.maximum(spec.amplitude, np.finfo(float).tiny) / floor)
    f = spec.frequency_hz
    usable = (f >= low * teeth) & (f < fs / 2 * 0.98)
    local_max = np.zeros_like(usable)
    local_max[1:-1] = (spec.amplitude[1:-1] >= spec.amplitude[:-2]) & (
        spec.amplitude[1:-1] >= spec.amplitude[2:])
    idx = np.flatnonzero(usable & local_max)
    if idx.size == 0:
        raise GearDesignError(
            f"no spectral line above {low * teeth:g} Hz (teeth x the lowest shaft speed "
            f"{low:g} Hz) below Nyquist {fs / 2:g} Hz: check the tooth count and fs"
        )
    # the largest lines and the most prominent ones (a strong low-frequency hump holds large
    # local maxima that are not lines; a noise-free record holds prominent side lobes)
    top = np.unique(np.concatenate([idx[np.argsort(prominence[idx])[::-1][:candidates]],
                                    idx[np.argsort(spec.amplitude[idx])[::-1][:candidates]]]))
    tol = 2.0 * spec.resolution_hz
    table = []
    for i in top:
        for h in (1, 2, 3):
            shaft = f[i] / (h * teeth)
            if not low <= shaft <= high:
                continue
            lines = np.array([k * teeth * shaft + s * shaft for k in (1, 2, 3) for s in (-1, 0, 1)])
            lines = lines[(lines > 0) & (lines < fs / 2 - tol)]
            if lines.size < 3:
                continue
            score = float(np.mean(_line_scores(spec, floor, lines)))
            table.append({"line_hz": float(f[i]), "harmonic": h, "shaft_hz": float(shaft),
                          "score_db": score, "amplitude": float(spec.amplitude[i])})
    if not table:
        raise GearDesignError(
            f"no mesh-line candidate gives a shaft speed in [{low:g}, {high:g}] Hz for "
            f"{teeth} teeth: check the tooth count and fs"
        )
    # ties (a mesh line and one sideband explain each other) go to the larger line
    table.sort(key=lambda row: (round(row["score_db"], 9), row["amplitude"]), reverse=True)
    best = table[0]
    hann = spectrum(x, fs, "hann")
    mesh = _refined(hann, float(hann.peak(teeth * best["shaft_hz"], tol)[0]))
    return mesh / teeth, table


def estimate_speed(signal, fs, teeth, harmonic: int = 1, nominal_hz=None, *,
                   bandwidth_hz=None) -> SpeedEstimate:
    r"""Instantaneous shaft speed from the phase of mesh harmonic ``harmonic``.

    Parameters
    ----------
    signal : array_like, shape (n,)
        Vibration samples, first at t = 0.
    fs : float
        Sampling rate [Hz].
    teeth : int
        Tooth count z of the gear on the shaft whose speed is wanted.
    harmonic : int
        Mesh harmonic h followed (1 = the mesh frequency); choose the cleanest line.
    nominal_hz : float, optional
        Approximate shaft frequency [Hz]: the line is searched for within +-5 % of
        h z nominal_hz. Default: found from the spectrum (:func:`mesh_from_spectrum`).
    bandwidth_hz : float, optional
        Half-width B of the pass band around the line [Hz]; default a quarter of the shaft
        frequency, so that the shaft-order sidebands (+-f_shaft) and those of a 2:1 gear
        (+-f_shaft/2) stay out. The speed may vary within +-B / (h z) Hz.

    Returns
    -------
    SpeedEstimate

    Examples
    --------
    A speed drifting 0.1 % at 0.5 Hz around 30 Hz, followed from the mesh line's phase; the
    TSA on the synthetic pulses keeps the unit mesh line whole:

    >>> import numpy as np
    >>> from geardyn import signals
    >>> fs = 25600.0
    >>> t = np.arange(int(3 * fs)) / fs
    >>> theta = 30.0 * t + 0.03 * (1 - np.cos(np.pi * t)) / np.pi  # shaft angle [rev]
    >>> x = np.cos(2 * np.pi * 23 * theta)
    >>> est = signals.estimate_speed(x, fs, teeth=23, nominal_hz=30.0)
    >>> lo, hi = est.drift_hz()
    >>> bool(29.95 < lo < 29.98 and 30.02 < hi < 30.05)
    True
    >>> sync = signals.tsa(x, fs, tacho=est.pulses, teeth=23)
    >>> round(float(sync.order_amplitudes()[23]), 3)
    1.0

    Notes
    -----
    The analytic band signal :math:`z(t)` is formed in the frequency domain (a flat band of
    half-width B/2 with raised-cosine edges to B); its unwrapped phase :math:`\varphi(t)` gives
    the shaft angle :math:`\theta = \varphi / (2\pi h z)` [rev] and the speed
    :math:`\dot\theta`. The first and last 2/B seconds carry the filter's edge transients and
    are dropped; the pulse times are where :math:`\theta` crosses whole revolutions
    (interpolated between samples). A phase that runs backwards (the line lost in noise) is
    refused rather than turned into a wrong angle.
    """
    x = as_signal("signal", signal, min_length=64)
    fs = require_fs(fs)
    teeth = require_int("teeth", teeth, low=1)
    harmonic = require_int("harmonic", harmonic, low=1)
    duration = x.size / fs
    spec = spectrum(x, fs, "hann")
    if nominal_hz is None:
        shaft0, _ = mesh_from_spectrum(x, fs, teeth)
        source = "from the spectrum"
    else:
        shaft0 = require_positive("nominal_hz", nominal_hz)
        source = f"around the nominal {shaft0:.6g} Hz"
    expected = harmonic * teeth * shaft0
    _below_nyquist(expected, fs, teeth, shaft0, harmonic)
    search = min(max(_SEARCH * expected, 2 * spec.resolution_hz), fs / 2 - expected)
    carrier = _refined(spec, float(spec.peak(expected, search)[0]))
    prominence = float(_prominence_db(spec, _floor(spec), carrier, spec.resolution_hz))
    if prominence < _MIN_PROMINENCE_DB:
        raise GearDesignError(
            f"no mesh line stands out near harmonic {harmonic} x {teeth} teeth x {shaft0:.6g} Hz"
            f" = {expected:.6g} Hz (the largest, at {carrier:.6g} Hz, is {prominence:.0f} dB "
            f"above the floor; {_MIN_PROMINENCE_DB:g} dB needed): check the tooth count and the "
            "speed, try another harmonic, or give a tacho"
        )
    shaft = carrier / (harmonic * teeth)
    half = 0.25 * shaft if bandwidth_hz is None else require_positive("bandwidth_hz",
                                                                      bandwidth_hz)
    if carrier - half <= 0 or carrier + half >= fs / 2:
        raise GearDesignError(
            f"bandwidth_hz must keep the band inside (0, fs/2 = {fs / 2:g}) Hz around the "
            f"line at {carrier:.6g} Hz; got {half:g} Hz"
        )
    edge = 2.0 / half
    if duration - 2 * edge < 2.0 / shaft:
        raise GearDesignError(
            f"signal must last at least {2 * edge + 2.0 / shaft:.3g} s to estimate the speed "
            f"(2 revolutions plus 2 x {edge:.3g} s of band-pass edges at bandwidth_hz="
            f"{half:.3g}); got {duration:.3g} s"
        )
    freq = np.fft.fftfreq(x.size, 1.0 / fs)
    offset = np.abs(freq - carrier)
    gain = np.where(offset <= half / 2, 1.0,
                    np.where(offset < half, 0.5 * (1 + np.cos(np.pi * (offset - half / 2)
                                                              / (half / 2))), 0.0))
    gain[freq <= 0] = 0.0
    analytic = np.fft.ifft(np.fft.fft(x) * (2.0 * gain))
    keep = slice(int(np.ceil(edge * fs)), x.size - int(np.ceil(edge * fs)))
    phase = np.unwrap(np.angle(analytic[keep]))
    envelope = np.abs(analytic[keep])
    time = np.arange(x.size)[keep] / fs
    turns = phase / (2.0 * np.pi * harmonic * teeth)
    step = np.diff(turns)
    if np.any(step <= 0):
        bad = int(np.argmax(step <= 0))
        raise GearDesignError(
            f"the phase of mesh harmonic {harmonic} at {carrier:.6g} Hz runs backwards at t = "
            f"{time[bad]:.4g} s (the line is lost in noise there): choose another harmonic, "
            "a narrower bandwidth_hz, or give a tacho"
        )
    shaft_hz = np.gradient(turns, 1.0 / fs)
    whole = np.arange(np.ceil(turns[0]), np.floor(turns[-1]) + 1)
    pulses = np.interp(whole, turns, time)
    if pulses.size < 3:
        raise GearDesignError(
            f"signal must hold at least 2 whole revolutions after the band-pass edges; got "
            f"{max(pulses.size - 1, 0)} in {duration:.3g} s"
        )
    mean = (pulses.size - 1) / (pulses[-1] - pulses[0])
    weak = float(np.mean(envelope < 0.1 * np.median(envelope)))
    if weak > 0.01:
        warnings.warn(
            f"the mesh line at {carrier:.6g} Hz fades below 10 % of its median level in "
            f"{100 * weak:.1f} % of the record: the angle (and the TSA) is unreliable there",
            GearDesignWarning, stacklevel=2,
        )
    freeze(time, shaft_hz, pulses)
    return SpeedEstimate(time, shaft_hz, pulses, float(mean), teeth, harmonic, carrier,
                         (carrier - half, carrier + half), weak, source)
