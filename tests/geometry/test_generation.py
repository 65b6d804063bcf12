"""Independent check of the analytic flank: simulate rack-cutter generation numerically.

No trochoid or involute formula is used here. The rack outline is built from its definition
(straight flank at alpha_0 through the reference-line point pi m / 4 from the space centre, tip
line h_a0 m below the reference line, tip round of radius rho tangent to both; reference line
x m outside the pitch circle). The gear rotates by phi while the rack translates by r phi (rolling
without slip on the pitch circle). The tooth is what no rack position covers, so the signed
distance of a point P to the generated flank is

    d(P) = max over phi of  g(P, phi),   g = signed distance from P into the rack at phi

(0 on the generated boundary, < 0 inside the tooth, > 0 in cut material). We evaluate d at points
of the analytic profile: a coarse scan of phi finds the candidate rack positions (every local
maximum; near an undercut crossing two positions compete), a vectorised golden-section search
refines each to ~1e-13 rad. The issue asks for agreement within 1 um at m = 2 mm.
"""

import math
import warnings

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from geardyn import GearDesignError, GearDesignWarning
from geardyn.geometry import FILLET, INVOLUTE, Gear

MODULE = 2e-3


def rack_penetration(px, py, phi, teeth, module, shift, alpha, ha0, rho):
    """Signed distance [m] from tooth point (px, py) into the rack at gear rotation phi.

    Only the rack tooth to the right of the space that forms the tooth matters for the right
    flank; near the flank its outline is a wedge (flank line, tip line) eroded by rho and grown
    back by rho, i.e. straight flank + tangent tip round.
    """
    r = teeth * module / 2
    # tooth frame -> fixed frame (gear turned clockwise by phi) -> rack frame (rack moved r phi);
    # rack frame: u from the space centre line, v upwards from the rolling line (pitch tangent)
    u = px * np.cos(phi) + py * np.sin(phi) - r * phi
    v = -px * np.sin(phi) + py * np.cos(phi) - r
    v_ref = shift * module  # rack reference line
    # corner of the eroded rack tooth = tip-round centre: offset lines meet
    v_c = v_ref - ha0 * module + rho
    u_c = (math.pi * module / 4 * math.cos(alpha) + rho
           - (v_c - v_ref) * math.sin(alpha)) / math.cos(alpha)
    du, dv = u - u_c, v - v_c
    n1 = du * math.cos(alpha) + dv * math.sin(alpha)  # into the rack across the flank
    n2 = dv  # into the rack across the tip line
    inside = (n1 >= 0) & (n2 >= 0)
    # outside the eroded wedge: distance to its two boundary rays
    t1 = np.maximum(-du * math.sin(alpha) + dv * math.cos(alpha), 0.0)
    dist1 = np.hypot(du + t1 * math.sin(alpha), dv - t1 * math.cos(alpha))
    dist2 = np.hypot(du - np.maximum(du, 0.0), dv)
    return np.where(inside, rho + np.minimum(n1, n2), rho - np.minimum(dist1, dist2))


def generated_distance(gear, px, py, scan=1500):
    """d(P) for each point: max over rack positions of the penetration (see module doc)."""
    args = (gear.teeth, gear.module, gear.profile_shift, gear.pressure_angle,
            gear.dedendum_coef, gear.tip_radius_coef * gear.module)
    span = 8 * gear.module / gear.pitch_radius  # rack travel +-8 m covers all cutting positions
    phi = np.linspace(-span, span, scan)
    g = rack_penetration(px[:, None], py[:, None], phi[None, :], *args)
    local_max = np.zeros_like(g, dtype=bool)
    local_max[:, 1:-1] = (g[:, 1:-1] >= g[:, :-2]) & (g[:, 1:-1] >= g[:, 2:])
    candidates = np.where(local_max, g, -np.inf)
    best = np.full(px.size, -np.inf)
    order = np.argsort(-candidates, axis=1)[:, :2]  # the two best rack positions per point
    golden = (math.sqrt(5) - 1) / 2
    for j in range(order.shape[1]):
        k = order[:, j]
        valid = np.isfinite(candidates[np.arange(px.size), k])
        k = np.clip(k, 1, scan - 2)
        lo, hi = phi[k - 1], phi[k + 1]
        for _ in range(70):  # bracket shrinks by 0.618 per step: 2*dphi*0.618^70 ~ 1e-17 rad
            c = hi - golden * (hi - lo)
            d = lo + golden * (hi - lo)
            left = rack_penetration(px, py, c, *args) > rack_penetration(px, py, d, *args)
            hi = np.where(left, d, hi)
            lo = np.where(left, lo, c)
        value = rack_penetration(px, py, 0.5 * (lo + hi), *args)
        best = np.maximum(best, np.where(valid, value, -np.inf))
    return best


CASES = [  # (teeth, profile_shift, undercut expected)
    (23, 0.0, False),
    (84, 0.0, False),
    (12, 0.0, True),
    (17, 0.3, False),
    (30, -0.3, False),
]


def make_gear(teeth, shift, tip_radius_coef):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GearDesignWarning)
        return Gear(teeth, MODULE, 20e-3, profile_shift=shift, tip_radius_coef=tip_radius_coef)


@pytest.mark.parametrize("tip_radius_coef", [0.25, 0.38])
@pytest.mark.parametrize(("teeth", "shift", "undercut"), CASES)
def test_analytic_profile_matches_numerical_generation(teeth, shift, undercut, tip_radius_coef):
    gear = make_gear(teeth, shift, tip_radius_coef)
    assert gear.undercut is undercut
    profile = gear.tooth_profile(points=240)
    # extra probes around the form point, where fillet and involute meet (or cross)
    xf, yf = gear.fillet_point(np.linspace(0.9, 1.0, 11))
    xi, yi = gear.involute_point(gear.form_radius + np.linspace(0, 0.05, 11) * MODULE)
    px = np.r_[profile.x, xf, xi]
    py = np.r_[profile.y, yf, yi]
    deviation = generated_distance(gear, px, py)
    # issue 2, item 5: within 1 um for m = 2 mm (measured ~1e-10 um: agreement to rounding)
    assert np.max(np.abs(deviation)) < 1e-6
    # every probe also lies on the boundary to far better than that: a tighter pin
    assert np.max(np.abs(deviation)) < 1e-9


def test_generation_check_detects_a_wrong_profile():
    # the check can fail: a flank 2 um too thick (outside the cut) or too thin is seen as such
    gear = make_gear(23, 0.0, 0.38)
    profile = gear.tooth_profile(points=60)
    inside = profile.segment == INVOLUTE
    # shifting involute points 2 um along x moves them >= 1.6 um along the flank normal
    thicker = generated_distance(gear, profile.x[inside] + 2e-6, profile.y[inside])
    assert np.all(thicker > 1e-6)
    thinner = generated_distance(gear, profile.x[inside] - 2e-6, profile.y[inside])
    assert np.all(thinner < -1e-6)
    # and on the fillet, moving points 2 um towards the centre line puts them inside the tooth
    fil = profile.segment == FILLET
    assert np.all(generated_distance(gear, profile.x[fil] - 2e-6, profile.y[fil]) < -1e-7)


def test_undercut_real_flank_lies_inside_both_curves():
    # z = 12: below the crossing the involute is cut away; the profile's fillet points there lie
    # inside the tooth bounded by the involute (smaller polar angle than the involute's)
    gear = make_gear(12, 0.0, 0.38)
    profile = gear.tooth_profile(points=400)
    fil = (profile.segment == FILLET) & (profile.radius > gear.base_radius)
    assert fil.any()
    polar = np.arctan2(profile.x[fil], profile.y[fil])
    involute = gear.half_angle(profile.radius[fil])
    # strictly inside except at the crossing itself (last point, equal to rounding)
    assert np.all(polar[:-1] < involute[:-1])
    assert polar[-1] == pytest.approx(involute[-1], abs=1e-12)



@settings(max_examples=12, deadline=None, derandomize=True)
@given(teeth=st.integers(8, 200), shift=st.floats(-0.5, 0.8), rho=st.floats(0.0, 0.4),
       angle=st.sampled_from([14.5, 17.5, 20.0, 22.5]))
def test_random_designs_match_numerical_generation(teeth, shift, rho, angle):
    # any valid design, undercut or not, sharp (rho = 0) or rounded cutter tip
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", GearDesignWarning)
            gear = Gear(teeth, MODULE, 20e-3, pressure_angle_deg=angle, profile_shift=shift,
                        tip_radius_coef=rho)
    except GearDesignError:
        assume(False)  # pointed tip, too deep an undercut...: rejected, not generated
    profile = gear.tooth_profile(points=80)
    deviation = generated_distance(gear, profile.x, profile.y)
    assert np.max(np.abs(deviation)) < 1e-9  # far inside the 1 um
    assert gear.root_radius < gear.form_radius < gear.tip_radius
