"""Faults in the FE model: crack seam (seed crack), cracks across the face, pit, missing tooth."""

import numpy as np
import pytest

from geardyn import Gear, MissingTooth, RootCrack, SurfacePit
from geardyn.stiffness.fe import FEMeshOptions, influence_table

# coarse test mesh; the seed-crack ratio on it is within 0.003 of the default and a finer mesh
COARSE = FEMeshOptions(flank_size=0.1, body_size=2.0, tooth_size=0.5, interior_size=0.15)
TEETH = (-1, 0, 1)


@pytest.fixture(scope="module")
def pinion():
    return Gear(23, 2e-3, 20e-3, bore_radius=10e-3)


@pytest.fixture(scope="module")
def radii(pinion):
    return np.linspace(pinion.form_radius, pinion.tip_radius, 5)


@pytest.fixture(scope="module")
def healthy(pinion, radii):
    return influence_table(pinion, radii, teeth=TEETH, mesh=COARSE)


@pytest.fixture(scope="module")
def cracked(pinion, radii):
    return influence_table(pinion, radii, teeth=TEETH, mesh=COARSE,
                           faults=(RootCrack("pinion", 0, depth=1e-3, angle_deg=45, start=0.5),))


def test_seed_crack_lowers_the_stiffness_as_the_independent_fe(healthy, cracked):
    # Issue 12 / REFERENCES 8: an independent plane FE finds cracked/healthy 0.77-0.79 at every
    # load height for the seed crack (1 mm, 45 deg, mid-fillet) on z = 23, bore 10 mm.
    # Measured here 0.775-0.791 (default and finer meshes, docs/fe.md).
    ratio = healthy.diagonal[1] / cracked.diagonal[1]
    assert np.all((ratio > 0.76) & (ratio < 0.80))


def test_seed_crack_stays_open_under_the_mesh_load(cracked):
    # REFERENCES 10: a traction-free seam is valid only if the faces separate under the load
    assert cracked.crack_opening.shape == (5,)
    assert np.all(cracked.crack_opening > 0)


def test_crack_weakens_its_neighbours_only_slightly(healthy, cracked):
    # the neighbours' own compliance changes by < 1 % (the crack lies under tooth 0 only)
    assert cracked.diagonal[[0, 2]] == pytest.approx(healthy.diagonal[[0, 2]], rel=1e-2)


def test_cracked_table_stays_symmetric_between_teeth(cracked):
    c = cracked.compliance
    assert np.abs(c[0, :, 1, :] - c[1, :, 0, :].T).max() < 1e-9 * np.abs(c[0, :, 1, :]).max()


def test_half_face_crack_is_two_planes_in_parallel(pinion, radii, healthy, cracked):
    # Half the face cracked: k = (k_healthy + k_cracked) / 2 exactly, by the parallel rule,
    # from two separately built plane models.
    half = influence_table(pinion, radii, teeth=TEETH, mesh=COARSE,
                           faults=(RootCrack("pinion", 0, face_length=10e-3),))
    expected = 0.5 * (1 / healthy.diagonal[1] + 1 / cracked.diagonal[1])
    assert 1 / half.diagonal[1] == pytest.approx(expected, rel=1e-9)


def test_pit_removes_section_only(pinion, radii, healthy):
    # the pitted slice is loaded on its recessed flank: a 0.5 mm deep pit over half the face
    # softens the tooth by a few per cent at most (the contact-width loss is the Hertz term's)
    pitted = influence_table(pinion, radii, teeth=TEETH, mesh=COARSE,
                             faults=(SurfacePit("pinion", 0),))
    ratio = healthy.diagonal[1] / pitted.diagonal[1]
    assert np.all((ratio > 0.9) & (ratio <= 1.0 + 1e-3))
    assert ratio.min() < 0.995  # and it does soften it


def test_missing_tooth_is_removed_from_the_body(pinion, radii, healthy):
    table = influence_table(pinion, radii, teeth=TEETH, mesh=COARSE,
                            faults=(MissingTooth("pinion", 0),))
    assert table.present.tolist() == [True, False, True]
    assert np.isnan(table.compliance[1]).all() and np.isnan(table.compliance[:, :, 1]).all()
    # its neighbours lose a little support from the body (< 2 %), never gain
    ratio = table.diagonal[[0, 2]] / healthy.diagonal[[0, 2]]
    assert np.all((ratio >= 1.0) & (ratio < 1.02))


def test_two_cracks_on_one_gear_are_refused(pinion, radii):
    from geardyn import GearDesignError

    with pytest.raises(GearDesignError, match="at most one root crack"):
        influence_table(pinion, radii, mesh=COARSE,
                        faults=(RootCrack("pinion", 0), RootCrack("pinion", 3)))


def test_crack_through_the_tooth_is_refused(pinion, radii):
    from geardyn import GearDesignError

    with pytest.raises(GearDesignError, match="leaves the gear"):
        influence_table(pinion, radii, mesh=COARSE,
                        faults=(RootCrack("pinion", 0, depth=12e-3, angle_deg=10),))  # bore


def test_crack_running_out_across_the_face_lies_between(pinion, radii, healthy, cracked):
    # depth 1 mm at one face, 0 at the other (4 plane slices): stiffer than the uniform 1 mm
    # crack, softer than the healthy tooth
    taper = influence_table(pinion, radii, teeth=TEETH, mesh=COARSE,
                            faults=(RootCrack("pinion", 0, depth=1e-3, depth_end=0.0),))
    k, k_h, k_c = (1 / t.diagonal[1] for t in (taper, healthy, cracked))
    assert np.all((k_c < k) & (k < k_h))
