"""Spectra against closed forms: sinusoid amplitude and frequency, window scalloping, dB, orders,
envelope of an AM carrier."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from geardyn import GearDesignError
from geardyn.signals import WINDOWS, envelope_spectrum, order_spectrum, spectrum

FS = 51200.0
N = 51200  # 1 s: 1 Hz bins


def tone(amplitude, frequency_hz, phase=0.3, n=N, fs=FS):
    t = np.arange(n) / fs
    return amplitude * np.cos(2 * np.pi * frequency_hz * t + phase)


@pytest.mark.parametrize("window", sorted(WINDOWS))
def test_on_bin_sinusoid_reads_its_amplitude_with_every_window(window):
    # A line on a bin is scaled by the coherent gain sum(w) exactly: reads A (Harris 1978).
    spec = spectrum(tone(2.5, 690.0), FS, window)
    frequency, amplitude = spec.peak(690.0, 3.0)
    assert frequency == 690.0
    assert amplitude == pytest.approx(2.5, rel=1e-9)


@pytest.mark.parametrize("offset", [0.1, 0.25, 0.37, 0.5])
def test_flattop_amplitude_off_bin_within_0_1_percent(offset):
    # HFT95 flat-top: maximum scalloping 0.0044 dB = 0.051 % (Heinzel et al. 2002, table).
    spec = spectrum(tone(1.7, 1000.0 + offset), FS, "flattop")
    _, amplitude = spec.peak(1000.0 + offset, 3.0)
    assert amplitude == pytest.approx(1.7, rel=1e-3)


@pytest.mark.parametrize("offset", [0.1, 0.25, 0.5])
def test_hann_scalloping_matches_closed_form(offset):
    # Hann kernel at offset delta bins (large-n limit): sinc(delta) / (1 - delta^2);
    # 0.8488 (-1.42 dB) at half a bin (Harris 1978, table 1). Finite-n error ~ 1/n^2.
    spec = spectrum(tone(1.0, 2000.0 + offset), FS, "hann")
    _, amplitude = spec.peak(2000.0 + offset, 0.5)
    expected = np.sinc(offset) / (1.0 - offset**2)
    assert amplitude == pytest.approx(expected, rel=1e-6)


def test_frequency_of_an_off_bin_tone_found_within_half_a_bin():
    # The largest bin of a Hann spectrum is the nearest bin to the true frequency.
    spec = spectrum(tone(1.0, 1234.4), FS)
    frequency, _ = spec.peak(1230.0, 10.0)
    assert abs(frequency - 1234.4) <= 0.5 * spec.resolution_hz


@pytest.mark.parametrize(("window", "tolerance"), [("hann", 1e-6), ("rectangular", 1e-3)])
@pytest.mark.parametrize("frequency_hz", [1234.37, 2000.5, 700.81])
def test_refined_peak_gives_frequency_and_amplitude_between_bins(window, tolerance,
                                                                 frequency_hz):
    # Two-bin interpolation is exact for one sinusoid in the large-n limit (Grandke 1983);
    # what is left is the leakage of the negative-frequency image and of the other tone:
    # ~1/(pi x 2000 bins) ~ 1e-4 for the rectangular window, ~1e-10 for Hann (side lobes
    # falling as 1/bin^3).
    x = tone(1.3, frequency_hz) + tone(0.2, 5000.0)
    spec = spectrum(x, FS, window)
    found, amplitude = spec.peak(frequency_hz, 2.0, refine=True)
    assert found == pytest.approx(frequency_hz, abs=tolerance * spec.resolution_hz)
    assert amplitude == pytest.approx(1.3, rel=tolerance)


def test_dc_and_db_levels():
    # A constant c reads c at 0 Hz (no doubling); 1e-3 re 1e-6 is 60 dB (20 log10 1000).
    spec = spectrum(np.full(1024, 0.2) + tone(1e-3, 5000.0, n=1024, fs=10240.0), 10240.0,
                    "rectangular", db=True, db_reference=1e-6)
    assert spec.amplitude[0] == pytest.approx(0.2, rel=1e-12)
    _, amplitude = spec.peak(5000.0, 1.0)
    assert 20 * np.log10(amplitude / 1e-6) == pytest.approx(60.0, abs=1e-9)
    assert spec.values[500] == pytest.approx(spec.level_db[500])
    assert spec.level_db[500] == pytest.approx(60.0, abs=1e-9)


def test_zero_padding_keeps_amplitude_and_refines_bins():
    # Padding to 4 n interpolates the spectrum: bins 0.25 Hz apart, the on-bin line still reads A.
    spec = spectrum(tone(3.0, 700.0), FS, "hann", nfft=4 * N)
    assert spec.resolution_hz == pytest.approx(0.25)
    assert spec.peak(700.0, 0.1)[1] == pytest.approx(3.0, rel=1e-9)


def test_order_spectrum_puts_the_mesh_line_on_order_23():
    # Reference rig: f_m = 23 x 30 Hz = 690 Hz, so the mesh line is order 23 exactly.
    spec = order_spectrum(tone(1.0, 690.0), FS, 30.0)
    assert spec.order[np.argmax(spec.amplitude)] == pytest.approx(23.0)
    assert spec.to_pandas().columns[0] == "order"


def test_envelope_spectrum_of_am_carrier_reads_carrier_times_index():
    # A (1 + m cos 2 pi f t) cos(2 pi f_c t): envelope A (1 + m cos), line A m at f.
    t = np.arange(N) / FS
    a, m = 2.0, 0.4
    x = a * (1 + m * np.cos(2 * np.pi * 30.0 * t)) * np.cos(2 * np.pi * 5000.0 * t)
    env = envelope_spectrum(x, FS, band=(4000.0, 6000.0))
    assert env.kind == "envelope"
    assert env.peak(30.0, 1.0)[1] == pytest.approx(a * m, rel=1e-2)
    assert env.amplitude[0] < 1e-3 * a * m  # mean removed


@settings(max_examples=20, deadline=None)
@given(scale=st.floats(1e-6, 1e6), seed=st.integers(0, 2**16))
def test_spectrum_is_linear_in_scale(scale, seed):
    # |DFT(c x)| = |c| |DFT(x)|: amplitudes scale, levels shift by 20 log10 c.
    x = np.random.default_rng(seed).standard_normal(256)
    a, b = spectrum(x, 1000.0), spectrum(scale * x, 1000.0)
    np.testing.assert_allclose(b.amplitude, scale * a.amplitude, rtol=1e-9, atol=0)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"signal": [0.0, np.nan, 1.0]},
         r"signal must be finite everywhere; got nan at index 1 \(1 non-finite of 3 samples\)"),
        ({"signal": np.zeros((2, 8))}, r"signal must be a 1-D array .* got shape \(2, 8\)"),
        ({"signal": [1.0]}, r"signal must have at least 2 samples; got 1"),
        ({"fs": -1.0}, r"fs must be in \(0, inf\); got -1.0"),
        ({"window": "hanning"}, r"window must be one of .*got 'hanning' \(did you mean 'hann'\?\)"),
        ({"nfft": 10}, r"nfft must be an integer in \[64, inf\]; got 10"),
        ({"signal": np.ones(8) * (1 + 1j)}, r"signal must be real-valued"),
    ],
)
def test_bad_input_names_parameter_range_and_value(kwargs, message):
    args = {"signal": np.ones(64), "fs": 1000.0} | kwargs
    with pytest.raises(GearDesignError, match=message):
        spectrum(args.pop("signal"), args.pop("fs"), **args)


def test_envelope_band_and_order_shaft_checked():
    with pytest.raises(GearDesignError,
                       match=r"band must satisfy 0 < low_hz < high_hz < fs/2 = 500 Hz"):
        envelope_spectrum(np.ones(100), 1000.0, band=(100.0, 600.0))
    with pytest.raises(GearDesignError, match=r"signal must have more than 27 samples for a "
                                              r"band-pass of filter_order=4; got 20"):
        envelope_spectrum(np.ones(20), 1000.0, band=(100.0, 200.0))
    with pytest.raises(GearDesignError, match=r"fs must be > 2 x the highest requested frequency"):
        order_spectrum(np.ones(100), 1000.0, 600.0)
    with pytest.raises(GearDesignError, match=r"frequency_hz must be in \[0, fs/2 = 500\] Hz"):
        spectrum(np.ones(100), 1000.0).peak(800.0)
    with pytest.raises(GearDesignError, match=r"refine needs window 'hann' or 'rectangular' "
                                              r"without zero padding; got window='flattop'"):
        spectrum(np.ones(100), 1000.0, "flattop").peak(100.0, refine=True)
