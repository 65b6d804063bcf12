"""FE influence coefficients of a whole gear: symmetry, rotation, planes, PE/FE, validation."""

import numpy as np
import pytest

from geardyn import Gear, GearDesignError, tooth_compliance
from geardyn.stiffness.fe import FEMeshOptions, influence_table

# coarse test mesh: within 0.2 % of the default mesh's compliance (measured, docs/fe.md)
COARSE = FEMeshOptions(flank_size=0.1, body_size=2.0, tooth_size=0.5, interior_size=0.15)


@pytest.fixture(scope="module")
def pinion():
    return Gear(23, 2e-3, 20e-3, bore_radius=10e-3)


@pytest.fixture(scope="module")
def radii(pinion):
    return np.linspace(pinion.form_radius, pinion.tip_radius, 6)


@pytest.fixture(scope="module")
def table(pinion, radii):
    return influence_table(pinion, radii, teeth=(-2, -1, 0, 1, 2), mesh=COARSE)


def test_shape_and_positive_diagonal(table, radii):
    assert table.compliance.shape == (5, radii.size, 5, radii.size)
    assert np.all(table.diagonal > 0)
    # the tooth is stiffest loaded at its root and softest at its tip
    assert np.all(np.diff(table.diagonal, axis=1) > 0)


def test_maxwell_betti_between_teeth(table):
    # Betti: the displacement of tooth j's contact patch under a load on tooth k equals that of
    # tooth k's patch under the same load on tooth j (work-conjugate read-out): symmetric to the
    # round-off of the factorisation (measured 4e-14).
    c = table.compliance
    for j in range(5):
        for k in range(5):
            if j != k:
                scale = np.abs(c[j, :, k, :]).max()
                assert np.abs(c[j, :, k, :] - c[k, :, j, :].T).max() < 1e-9 * scale


def test_every_loaded_tooth_is_the_same_tooth(table):
    # Rotational symmetry of the healthy gear: each tooth of the window, meshed separately and
    # rotated into place, has the same own compliance (mesh differences only: < 0.2 %).
    diag = table.diagonal
    assert diag == pytest.approx(np.broadcast_to(diag[2], diag.shape), rel=2e-3)
    # and the two neighbours of tooth 0 are loaded alike through the body (mirror images)
    c = table.compliance
    assert np.diagonal(c[1, :, 2, :]) == pytest.approx(np.diagonal(c[3, :, 2, :]), rel=2e-3)


def test_driven_orientation_mirrors_the_offsets(pinion, radii, table):
    # driving=False numbers the teeth the other way round the same body (offset +1 = the
    # neighbour on the loaded flank's side): the same model with offsets t -> -t
    driven = influence_table(pinion, radii, teeth=(-2, -1, 0, 1, 2), mesh=COARSE, driving=False)
    flip = [4, 3, 2, 1, 0]
    mirrored = table.compliance[flip][:, :, flip]
    np.testing.assert_allclose(driven.compliance, mirrored, rtol=1e-9)
    # and the two sides differ: the loaded flank's neighbour is not the other one
    c = table.compliance
    assert np.abs(c[3, 0, 2, -1] / c[1, 0, 2, -1] - 1) > 1e-3


def test_neighbours_move_with_the_loaded_tooth_through_the_body(table):
    # coupling: positive and smaller than the loaded tooth's own deflection, decaying with the
    # distance (the shared body and the torsion of the rim about the clamped bore)
    c = table.compliance
    own = table.diagonal[2]
    near, far = np.diagonal(c[3, :, 2, :]), np.diagonal(c[4, :, 2, :])
    assert np.all((0 < far) & (far < near) & (near < own))


def test_plane_strain_is_stiffer_than_plane_stress(pinion, radii):
    # REFERENCES 8: plane strain 7-9 % stiffer for this face width. Bounds: E' = E/(1-nu^2)
    # in every term would give 1/(1-nu^2) = 1.099; in-plane shear keeps G, so less.
    strain = influence_table(pinion, radii, teeth=(0,), mesh=COARSE).diagonal[0]
    stress = influence_table(pinion, radii, teeth=(0,), mesh=COARSE,
                             elasticity="plane_stress").diagonal[0]
    ratio = stress / strain  # stiffness ratio strain / stress
    assert np.all((ratio > 1.05) & (ratio < 1 / (1 - 0.3**2)))


def test_pe_is_softer_than_fe_as_the_independent_fe_found(pinion, radii, table):
    # Issue 12: an independent converged plane FE (whole gear, bore clamped, same read-out)
    # finds the PE 6-11 % too soft for z = 23, bore 10 mm. Measured here 8-11 % (docs/fe.md).
    pe = tooth_compliance(pinion, radii).total
    ratio = table.diagonal[2] / pe  # k_PE / k_FE
    assert np.all((ratio > 0.86) & (ratio < 0.95))


def test_fe_tooth_compliance_record(pinion):
    r = np.array([0.0222, 0.023, 0.0241])
    fe = tooth_compliance(pinion, r, model="fe", mesh=COARSE)
    pe = tooth_compliance(pinion, r)
    # the PE terms scaled to the FE total: same shares, same load geometry
    assert fe.bending / fe.total == pytest.approx(pe.bending / pe.total, rel=1e-12)
    assert fe.u_f == pytest.approx(pe.u_f, rel=1e-12)
    # interpolated from the cached 17-radius grid; a direct FE table at these radii agrees to
    # the mesh noise of the patch sliding over the elements (measured +-2e-4 on the default
    # mesh, 8e-4 on this coarse one; 9e-4 within a patch width of the tip, docs/fe.md)
    direct = influence_table(pinion, r, teeth=(0,), mesh=COARSE).diagonal[0]
    assert fe.total == pytest.approx(direct, rel=2e-3)


@pytest.mark.parametrize("kwargs, words", [
    ({"radii": [0.03]}, "radii must be in"),
    ({"teeth": (0, 0)}, "teeth must be distinct"),
    ({"teeth": (20,)}, "teeth must be an integer in"),
    ({"elasticity": "plane"}, "elasticity must be one of"),
    ({"mesh": {"flank_size": 0.1}}, "mesh must be a FEMeshOptions"),
])
def test_bad_input_names_the_parameter(pinion, kwargs, words):
    args = {"radii": [0.023], **kwargs}
    with pytest.raises(GearDesignError, match=words):
        influence_table(pinion, args.pop("radii"), **args)


def test_mesh_options_are_validated():
    with pytest.raises(GearDesignError, match="flank_size must be in"):
        FEMeshOptions(flank_size=0.0)
    with pytest.raises(GearDesignError, match="face_slices must be an integer"):
        FEMeshOptions(face_slices=0)


def test_model_choice_is_validated(pinion):
    with pytest.raises(GearDesignError, match="model must be one of"):
        tooth_compliance(pinion, 0.023, model="fem")
    with pytest.raises(GearDesignError, match="root must be 'trochoid'"):
        tooth_compliance(pinion, 0.023, model="fe", root="simplified")


def test_single_pair_stiffness_in_the_iso_6336_range(reference_pair):
    # ISO 6336-1 method B: c' b = 2.734e8 N/m for the reference pair (docs/stiffness.md). The
    # pair at its pitch point on FE teeth + Hertz (once): within 15 %, the tolerance the PE
    # model's ISO check uses (measured +2.0 % on the default mesh; PE -4.5 %, docs/fe.md).
    from geardyn import iso6336
    from geardyn.stiffness.hertz import hertz_stiffness

    p, g = reference_pair.pinion, reference_pair.gear
    s = reference_pair.pitch_point_position
    r_p = np.hypot(p.base_radius, s)
    r_g = np.hypot(g.base_radius, reference_pair.line_of_action_length - s)
    c_p = tooth_compliance(p, r_p, model="fe", mesh=COARSE).total
    c_g = tooth_compliance(g, r_g, model="fe", mesh=COARSE).total
    k_h = hertz_stiffness(p.face_width, p.material.youngs_modulus, p.material.poisson_ratio)
    k_pair = 1.0 / (c_p + c_g + 1.0 / k_h)
    iso = iso6336.method_b(reference_pair).single_pair_stiffness
    assert k_pair == pytest.approx(iso, rel=0.15)


@pytest.mark.slow
def test_default_mesh_is_converged(pinion):
    # issue 12: the default mesh within 0.5 % of a finer one (every size halved); measured
    # 0.15 % (z = 23) to 0.5 % (z = 84), docs/fe.md
    r = np.linspace(pinion.form_radius, pinion.tip_radius, 5)
    default = influence_table(pinion, r, teeth=(0,)).diagonal[0]
    finer = influence_table(pinion, r, teeth=(0,), mesh=FEMeshOptions().scaled(0.5)).diagonal[0]
    assert default == pytest.approx(finer, rel=5e-3)
