"""compare(): both records through one analysis; a record compared with itself differs by 0,
and a known change (a runout, a drift) shows where it should."""

from __future__ import annotations

import numpy as np
import pytest

import geardyn
from geardyn.measurement import MeasurementChain, SpeedFluctuation, simulate_measurement
from geardyn.measurement.compare import compare

FS = 25600.0


@pytest.fixture(scope="module")
def records(rig_23_46):
    base = rig_23_46(errors=geardyn.GearErrors(pinion_runout=2e-6))
    other = rig_23_46(errors=geardyn.GearErrors(pinion_runout=4e-6))
    drift = MeasurementChain(speed=SpeedFluctuation(drift_std=3e-4, drift_time_constant=1.0))
    a = simulate_measurement(base, 3.0, drift, seed=2, fs=FS).signal
    b = simulate_measurement(other, 3.0, None, fs=FS).signal
    return a, b


def test_a_record_compared_with_itself_differs_by_nothing(records):
    a, _ = records
    table = compare(a, a, FS, teeth=(23, 46), nominal_shaft_hz=2000 / 60).table()
    assert np.allclose(table["difference"].to_numpy(dtype=float), 0.0, atol=1e-9)


def test_compare_shows_the_runout_and_the_drift(records):
    a, b = records
    result = compare(a, b, FS, teeth=(23, 46), nominal_shaft_hz=2000 / 60,
                     simulated_shaft_hz=2000 / 60)
    table = result.table()
    # twice the runout: the pinion sidebands rise by 20 log10(2) = 6 dB (linear in the runout
    # while no pair loses contact; measured 6.0)
    assert table.loc["h1-fp_db", "difference"] == pytest.approx(6.0, abs=0.5)
    assert table.loc["h1+fp_db", "difference"] == pytest.approx(6.0, abs=0.5)
    # the drifting record loses part of its mesh line in the TSA, the constant one keeps it
    assert table.loc["tsa_mesh_retention", "simulated"] > 0.99
    assert table.loc["tsa_mesh_retention", "measured"] < table.loc["tsa_mesh_retention",
                                                                   "simulated"]
    fig = result.figure()
    assert len(fig.axes) == 4
