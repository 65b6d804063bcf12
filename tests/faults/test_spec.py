"""Fault specs: validation at construction, and the text form used by the CLI."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from geardyn import GearDesignError
from geardyn.faults import MissingTooth, RootCrack, SurfacePit, format_fault, parse_fault


def test_defaults_are_the_seed_faults():
    # seed paper, "Simulation analysis": 1 mm / 45 deg crack from the middle of the fillet;
    # 1 mm x 10 mm x 0.5 mm pit at the pitch point
    crack, pit = RootCrack(), SurfacePit()
    assert (crack.depth, crack.angle_deg, crack.start) == (1e-3, 45.0, 0.5)
    assert (pit.length, pit.width, pit.depth, pit.center_radius) == (1e-3, 10e-3, 0.5e-3, None)
    assert not crack.is_sliced and RootCrack(depth_end=0.0).is_sliced


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: RootCrack(gear="pinon"), r"gear must be one of 'pinion', 'gear'; got 'pinon' "
                                          r"\(did you mean 'pinion'\?\)"),
        (lambda: MissingTooth(gear="wheel"), r"gear must be one of .*got 'wheel'"),
        (lambda: RootCrack(tooth=-1), r"tooth must be an integer in \[0, inf\]; got -1"),
        (lambda: SurfacePit(tooth=1.5), r"tooth must be an integer; got 1.5"),
        (lambda: RootCrack(depth=-1e-3), r"depth must be in \(0, inf\); got -0.001"),
        (lambda: RootCrack(depth=0.0), r"depth must be in \(0, inf\); got 0.0"),
        (lambda: RootCrack(angle_deg=95.0), r"angle_deg must be in \[0, 90\]; got 95.0"),
        (lambda: RootCrack(start=1.2), r"start must be in \[0, 1\]; got 1.2"),
        (lambda: RootCrack(depth_end=-1e-4), r"depth_end must be in \[0, inf\); got -0.0001"),
        (lambda: RootCrack(face_length=0.0), r"face_length must be in \(0, inf\); got 0.0"),
        (lambda: RootCrack(slices=0), r"slices must be an integer in \[1, 1000\]; got 0"),
        (lambda: RootCrack(depth=float("nan")), r"depth must be a finite real number; got nan"),
        (lambda: SurfacePit(length=-1e-3), r"length must be in \(0, inf\); got -0.001"),
        (lambda: SurfacePit(width=0), r"width must be in \(0, inf\); got 0.0"),
        (lambda: SurfacePit(depth=-0.5e-3), r"depth must be in \(0, inf\); got -0.0005"),
        (lambda: SurfacePit(center_radius=-0.02), r"center_radius must be in \(0, inf\)"),
        (lambda: SurfacePit(face_center=-1e-3), r"face_center must be in \[0, inf\)"),
    ],
)
def test_bad_spec_names_parameter_range_and_value(make, match):
    with pytest.raises(GearDesignError, match=match):
        make()


def test_specs_are_frozen_and_hashable():
    crack = RootCrack()
    with pytest.raises(AttributeError):
        crack.depth = 2e-3  # type: ignore[misc]
    assert len({RootCrack(), RootCrack(), SurfacePit()}) == 2


def test_parse_examples_of_the_cli():
    crack = RootCrack(depth=1e-3, angle_deg=45)
    assert parse_fault("crack:pinion:0:depth=1e-3,angle_deg=45") == crack
    assert parse_fault("pit:gear:5:length=2e-3") == SurfacePit(gear="gear", tooth=5, length=2e-3)
    assert parse_fault(" missing:pinion:3 ") == MissingTooth(tooth=3)
    assert parse_fault("pit:pinion:1:center_radius=none") == SurfacePit(tooth=1)
    assert parse_fault("crack:gear:2:depth_end=0,slices=8").slices == 8


@pytest.mark.parametrize(
    "text, match",
    [
        ("crak:pinion:0", r"fault kind must be one of 'crack', 'pit', 'missing'; got 'crak' "
                          r"\(did you mean 'crack'\?\)"),
        ("crack:pinon:0", r"gear must be one of .*\(did you mean 'pinion'\?\)"),
        ("crack:pinion:0:dept=1e-3", r"unknown crack option 'dept' \(did you mean 'depth'\?\)"),
        ("pit:gear:1:lenght=1e-3", r"unknown pit option 'lenght' \(did you mean 'length'\?\)"),
        ("missing:pinion:3:depth=1", r"unknown missing option 'depth'; allowed: none"),
        ("crack:pinion:x", r"tooth must be an integer in \[0, inf\); got 'x'"),
        ("crack:pinion", r"fault must look like 'kind:gear:tooth"),
        ("crack:pinion:0:depth", r"fault option must be key=value; got 'depth'"),
        ("pit:gear:1:width=abc", r"width must be a number; got 'abc'"),
        ("crack:pinion:0:slices=2.5", r"slices must be an integer; got '2.5'"),
        ("crack:pinion:0:depth=-1e-3", r"depth must be in \(0, inf\); got -0.001"),
    ],
)
def test_parse_errors_name_the_bad_part(text, match):
    with pytest.raises(GearDesignError, match=match):
        parse_fault(text)


def test_parse_rejects_non_text():
    with pytest.raises(GearDesignError, match=r"fault must be a string"):
        parse_fault(3)  # type: ignore[arg-type]


_sizes = st.floats(1e-6, 5e-3, allow_nan=False)
_faults = st.one_of(
    st.builds(RootCrack, gear=st.sampled_from(["pinion", "gear"]), tooth=st.integers(0, 200),
              depth=_sizes, angle_deg=st.floats(0, 90), start=st.floats(0, 1),
              depth_end=st.none() | st.floats(0, 5e-3), slices=st.integers(1, 50)),
    st.builds(SurfacePit, gear=st.sampled_from(["pinion", "gear"]), tooth=st.integers(0, 200),
              length=_sizes, width=_sizes, depth=_sizes,
              center_radius=st.none() | st.floats(1e-3, 1.0)),
    st.builds(MissingTooth, gear=st.sampled_from(["pinion", "gear"]), tooth=st.integers(0, 200)),
)


@settings(max_examples=60, deadline=None)
@given(_faults)
def test_text_form_round_trips(fault):
    # format_fault writes floats with repr, which parses back to the same double
    assert parse_fault(format_fault(fault)) == fault


def test_specs_pickle_for_worker_processes():
    # datasets ship fault specs to process pools and Dask workers
    import pickle

    for fault in (RootCrack(depth_end=0.0, slices=5), SurfacePit(center_radius=0.024),
                  MissingTooth(gear="gear", tooth=7)):
        assert pickle.loads(pickle.dumps(fault)) == fault
