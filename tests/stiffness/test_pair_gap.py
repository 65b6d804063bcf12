"""MeshStiffness with extension zones: pair_gap and the corner-contact slots."""

import numpy as np
import pytest

from geardyn._errors import GearDesignError
from geardyn.faults import MissingTooth, RootCrack
from geardyn.geometry.contact import no_load_gap
from geardyn.stiffness.tvms import mesh_stiffness

pytestmark = pytest.mark.filterwarnings("ignore:fillet-foundation fit")


@pytest.fixture(scope="module")
def records(reference_pair):
    return (mesh_stiffness(reference_pair, points_per_mesh=100),
            mesh_stiffness(reference_pair, points_per_mesh=100, extension_gap=200e-6))


def test_extension_leaves_the_geometric_tvms_unchanged(records):
    plain, extended = records
    # the TVMS figures are the geometric ones: same totals and counts, bit for bit
    assert np.array_equal(plain.total, extended.total)
    assert np.array_equal(plain.pairs_in_contact, extended.pairs_in_contact)
    assert plain.extension_gap == 0.0 and extended.extension_gap == 200e-6
    # a record without extension has pair_gap 0 wherever a slot is occupied
    occupied = np.isfinite(plain.pair_position)
    assert np.all(plain.pair_gap[occupied] == 0.0) and np.all(np.isnan(plain.pair_gap[~occupied]))
    # 1.71 pairs on [A, E]; the zones add 2.2 + 2.9 mm = 0.87 base pitches: up to 3 slots
    assert plain.pair_stiffness.shape[0] == 2 and extended.pair_stiffness.shape[0] == 3


def test_pair_gap_is_the_corner_gap_outside_and_zero_on_the_path(reference_pair, records):
    _, ext = records
    occupied = np.isfinite(ext.pair_position)
    s, gap = ext.pair_position[occupied], ext.pair_gap[occupied]
    a, e = reference_pair.contact_start_position, reference_pair.contact_end_position
    inside = (s >= a) & (s <= e)
    assert np.all(gap[inside] == 0.0)
    np.testing.assert_allclose(gap[~inside], no_load_gap(reference_pair, s[~inside]), rtol=1e-12)
    assert gap.max() <= 200e-6 and gap[~inside].min() > 0.0


def test_extension_pairs_carry_their_own_end_stiffness(reference_pair):
    # before A the stiffness at A, after E at the last node on the path; a cracked tooth's
    # pairs its own (cracked) end values, a missing tooth's pairs nothing
    faults = (RootCrack("pinion", 5), MissingTooth("pinion", 9))
    ms = mesh_stiffness(reference_pair, points_per_mesh=100, faults=faults, extension_gap=200e-6)
    a = reference_pair.contact_start_position
    for tooth in (0, 5, 9):
        mine = ms.pinion_tooth == tooth
        s, k = ms.pair_position[mine], ms.pair_stiffness[mine]
        on_path = ms.pair_gap[mine] == 0.0
        k_start = k[on_path][np.argmin(s[on_path])]
        k_end = k[on_path][np.argmax(s[on_path])]
        assert np.all(k[~on_path & (s < a)] == k_start)
        assert np.all(k[~on_path & (s > a)] == k_end)
        if tooth == 9:
            assert np.all(k == 0.0)
        else:
            assert k_start > 0 and k_end > 0
    healthy_end = ms.pair_stiffness[(ms.pinion_tooth == 0) & (ms.pair_gap > 0)].max()
    cracked_end = ms.pair_stiffness[(ms.pinion_tooth == 5) & (ms.pair_gap > 0)].max()
    assert cracked_end < healthy_end  # the crack softens its pair at A and E too


def test_exports_carry_the_gap(records):
    _, ext = records
    assert ext.to_xarray()["pair_gap"].attrs["units"] == "m"
    assert "pair_gap_2" in ext.to_pandas().columns


def test_bad_extension_gap_is_refused(reference_pair):
    with pytest.raises(GearDesignError, match=r"extension_gap must be in \[0, 0.001\]; got 0.01"):
        mesh_stiffness(reference_pair, points_per_mesh=20, extension_gap=0.01)
