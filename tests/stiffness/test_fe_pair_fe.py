"""mesh_stiffness(model="fe"): the coupled FE pair against the issue's independent FE pair.

Issue 12 (an independent plane FE pair, whole gears, bores clamped, coupling of the loaded
neighbouring teeth through the body): the PE TVMS of the 23/84 pair (m = 2 mm, W = 20 mm,
bores 10 / 30 mm) is +22 % in double contact, -8 % in single contact and +14 % in the mean
against it. So FE_ours / FE_independent = (PE / FE_ours) / (PE / FE_independent), from
figures this code did not produce.
"""

import numpy as np
import pytest

from geardyn import Gear, GearPair
from geardyn.stiffness import iso6336
from geardyn.stiffness.fe import FEMeshOptions
from geardyn.stiffness.fe.pair import coupled_mesh_stiffness
from geardyn.stiffness.fe.source import fe_table_source
from geardyn.stiffness.tvms import mesh_stiffness

pytestmark = [pytest.mark.slow, pytest.mark.filterwarnings("ignore:fillet-foundation fit")]

# i12a's coarse test mesh: within 0.06 % of the default mesh's compliance (docs/fe.md); the
# pair figures below moved by < 0.1 % against the default mesh (measured)
COARSE = FEMeshOptions(flank_size=0.08, body_size=1.0, tooth_size=0.3)
POINTS = 50


@pytest.fixture(scope="module")
def issue_pair():
    return GearPair(Gear(23, 2e-3, 20e-3, bore_radius=10e-3),
                    Gear(84, 2e-3, 20e-3, bore_radius=30e-3))


@pytest.fixture(scope="module")
def records(issue_pair):
    fe = mesh_stiffness(issue_pair, points_per_mesh=POINTS, model="fe", mesh=COARSE)
    pe = mesh_stiffness(issue_pair, points_per_mesh=POINTS)
    return fe, pe


def test_pair_tvms_within_5_percent_of_the_independent_coupled_fe(records):
    # measured: PE / FE = +20.9 % (double), -8.4 % (single), +14.3 % (mean), i.e. our FE is
    # within 0.9 % / 0.5 % / 0.2 % of the independent FE; the issue's bar is 5 %, its figures
    # are rounded to 1 %, so 3 % is asserted.
    fe, pe = records
    double = pe.pairs_in_contact == 2
    assert np.array_equal(double, fe.pairs_in_contact == 2)
    issue = {"double": 1.22, "single": 0.92, "mean": 1.14}
    ours = {"double": pe.total[double].mean() / fe.total[double].mean(),
            "single": pe.total[~double].mean() / fe.total[~double].mean(),
            "mean": pe.mean / fe.mean}
    for key, ratio in issue.items():
        assert ratio / ours[key] == pytest.approx(1.0, abs=0.03), key
    assert fe.model == "fe"


def test_coupling_softens_double_contact_by_about_a_third(issue_pair, records):
    # The same FE tables with the cross-tooth blocks removed (independent pairs): single
    # contact unchanged to rounding, double contact stiffer. Expected from the issue's
    # independent FE: independent PE pairs are 22 % too stiff in double contact although each
    # PE tooth is about 8 % too soft (single contact), so independent FE pairs would be
    # 1.22 / 0.92 - 1 = 33 % too stiff; asserted 25-40 %, measured 31.0 %. Per-pair
    # stiffnesses add up to k_m.
    fe, _ = records
    source = fe_table_source(mesh=COARSE)

    class Uncoupled:
        def __init__(self, table):
            self.radii, self.teeth = table.radii, table.teeth
            c = np.array(table.compliance)
            own = np.arange(c.shape[0])
            keep = np.zeros_like(c)
            keep[own, :, own, :] = c[own, :, own, :]
            self.compliance = keep

    alone = coupled_mesh_stiffness(issue_pair, lambda *a: Uncoupled(source(*a)),
                                   points_per_mesh=POINTS)
    single = fe.pairs_in_contact == 1
    np.testing.assert_allclose(fe.total[single], alone.total[single], rtol=1e-12)
    double = ~single
    softer = alone.total[double].mean() / fe.total[double].mean() - 1.0
    assert 0.25 < softer < 0.40
    np.testing.assert_allclose(fe.pair_stiffness.sum(axis=0), fe.total, rtol=1e-12)


def test_fe_mean_within_iso_6336_range(issue_pair, records):
    # ISO 6336-1 method B c_gamma_alpha b (REFERENCES 5, +-15 % expected): measured -5.7 %.
    fe, _ = records
    iso = iso6336.method_b(issue_pair)
    assert fe.mean / iso.mesh_stiffness == pytest.approx(1.0, abs=0.15)
