"""Sideband tables against closed forms: AM (m/2 per sideband), PM (Bessel J_n), SER."""

import numpy as np
import pytest
from scipy.special import jv

from geardyn import GearDesignError
from geardyn.signals import sidebands, spectrum

FS = 51200.0
F_SHAFT = 30.0  # reference rig pinion, 1800 rpm
F_MESH = 690.0  # 23 teeth x 30 Hz


def am_signal(m_by_harmonic, f_shaft=F_SHAFT, f_mesh=F_MESH, duration=1.0):
    t = np.arange(int(duration * FS)) / FS
    x = np.zeros_like(t)
    for h, (a, m) in m_by_harmonic.items():
        x += a * (1 + m * np.cos(2 * np.pi * f_shaft * t)) * np.cos(2 * np.pi * h * f_mesh * t + h)
    return x


def test_am_carrier_sidebands_are_m_over_2_and_ser_is_m():
    # A (1 + m cos w_r t) cos w_m t = A cos w_m t + (A m / 2) [cos(w_m - w_r)t + cos(w_m + w_r)t]
    table = sidebands(am_signal({1: (1.0, 0.2), 2: (0.5, 0.6), 3: (0.3, 0.0)}), FS, F_MESH,
                      F_SHAFT)
    df = table.to_pandas()
    assert len(df) == 3 * 13  # 3 harmonics x (6 lower + carrier + 6 upper)
    first = df[(df.harmonic == 1) & (df.order.abs() == 1)]
    np.testing.assert_allclose(first.amplitude, 0.1, rtol=1e-3)
    np.testing.assert_allclose(first.relative_db, 20 * np.log10(0.2 / 2), atol=0.01)
    second = df[(df.harmonic == 2) & (df.order.abs() == 1)]
    np.testing.assert_allclose(second.relative_db, 20 * np.log10(0.6 / 2), atol=0.01)
    carrier = df[df.order == 0]
    np.testing.assert_allclose(carrier.amplitude, [1.0, 0.5, 0.3], rtol=1e-3)
    np.testing.assert_allclose(carrier.frequency_hz, [690.0, 1380.0, 2070.0])
    # SER = 2 (m/2) / 1 = m; the flat-top's side lobes (-95 dB) leave the rest at ~1e-5.
    np.testing.assert_allclose(table.ser, [0.2, 0.6, 0.0], atol=1e-3)
    assert table.ser_by_harmonic()[2] == pytest.approx(0.6, abs=1e-3)


def test_off_bin_sidebands_read_with_the_flat_top_to_0_1_percent():
    # Shaft at 29.7 Hz over 1 s: lines between bins; HFT95 scalloping < 0.05 %.
    f_shaft, f_mesh = 29.7, 23 * 29.7
    table = sidebands(am_signal({1: (1.0, 0.5)}, f_shaft, f_mesh), FS, f_mesh, f_shaft,
                      harmonics=(1,), orders=(1, 2))
    df = table.to_pandas().set_index("order")
    assert df.amplitude[0] == pytest.approx(1.0, rel=1e-3)
    assert df.amplitude[-1] == pytest.approx(0.25, rel=1e-3)
    assert df.amplitude[1] == pytest.approx(0.25, rel=1e-3)
    assert abs(df.frequency_hz[1] - (f_mesh + f_shaft)) <= 0.5  # nearest 1 Hz bin


def test_phase_modulation_sidebands_follow_bessel_functions():
    # cos(w_m t + beta sin w_r t) = sum_n J_n(beta) cos((w_m + n w_r) t): |J_n| per order.
    beta = 0.8
    t = np.arange(int(FS)) / FS
    x = np.cos(2 * np.pi * F_MESH * t + beta * np.sin(2 * np.pi * F_SHAFT * t))
    table = sidebands(x, FS, F_MESH, F_SHAFT, harmonics=(1,), orders=range(1, 7))
    orders = table.order
    np.testing.assert_allclose(table.amplitude, np.abs(jv(orders, beta)), atol=2e-5)
    expected_ser = 2 * np.abs(jv(np.arange(1, 7), beta)).sum() / jv(0, beta)
    assert table.ser[0] == pytest.approx(expected_ser, rel=1e-3)


def test_a_precomputed_spectrum_gives_the_same_table():
    x = am_signal({1: (1.0, 0.3)})
    direct = sidebands(x, FS, F_MESH, F_SHAFT, harmonics=(1,))
    spec = spectrum(x, FS, "flattop")
    again = sidebands(spec, None, F_MESH, F_SHAFT, harmonics=(1,))
    np.testing.assert_array_equal(direct.amplitude, again.amplitude)
    assert again.ser[0] == pytest.approx(0.3, abs=1e-3)  # closed form: SER = m


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"fs": 4000.0}, r"fs must be > 2 x the highest requested frequency \(harmonic 3 \+ 6 "
                         r"shaft orders\) = 4500 Hz, set by harmonics and orders; got fs=4000"),
        ({"orders": range(1, 30)}, r"orders must keep the lower sidebands above 0 Hz"),
        ({"tolerance_hz": 20.0}, r"tolerance_hz must be in \(0, shaft_frequency_hz / 2 = 15\) Hz"),
        ({"harmonics": (0, 1)}, r"harmonics must be an integer in \[1, inf\]; got 0"),
        ({"shaft_frequency_hz": -30.0}, r"shaft_frequency_hz must be in \(0, inf\); got -30.0"),
        ({"fs": None}, r"fs must be given with a signal; got None"),
    ],
)
def test_bad_requests_raise_clear_errors(kwargs, message):
    args = {"fs": FS, "mesh_frequency_hz": F_MESH, "shaft_frequency_hz": F_SHAFT} | kwargs
    fs = args.pop("fs")
    x = np.cos(2 * np.pi * F_MESH * np.arange(4096) / (fs or FS))
    with pytest.raises(GearDesignError, match=message):
        sidebands(x if fs != FS else am_signal({1: (1.0, 0.1)}), fs, **args)


def test_too_short_a_record_cannot_resolve_sidebands():
    # 0.05 s gives 20 Hz bins, wider than f_shaft / 4 = 7.5 Hz.
    x = np.cos(2 * np.pi * F_MESH * np.arange(2560) / FS)
    with pytest.raises(GearDesignError, match=r"too short to resolve sidebands 30 Hz apart"):
        sidebands(x, FS, F_MESH, F_SHAFT)
