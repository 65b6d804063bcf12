"""The bad-input probe: every public entry point refuses bad input the same way.

Each row is one input a hostile but realistic user gives (issue 13 lists where the earlier
probe found holes). The API must raise ``geardyn.GearDesignError`` (never a raw TypeError,
AttributeError, MemoryError or a NaN), the CLI must exit 2 with one line on stderr; both must
name the parameter (the option on the command line) and say what was given ("got ...").
"""

from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import geardyn
from geardyn import (
    Gear,
    GearDesignError,
    GearPair,
    Material,
    MissingTooth,
    RootCrack,
    SurfacePit,
    mesh_stiffness,
    simulate,
    simulate_batch,
    tooth_compliance,
)
from geardyn import signals as sg
from geardyn.calibration import Parameter, Rig, calibrate, line_features, tsa_mesh_retention
from geardyn.dynamics.housing import Housing
from geardyn.faults import check_faults, parse_fault
from geardyn.measurement import (
    ColouredNoise,
    ImpulsiveNoise,
    MeasurementChain,
    SensorPath,
    ShaftLine,
    SpeedFluctuation,
    ToneLine,
    apply_chain,
)
from geardyn.measurement.compare import compare

NAN, INF = math.nan, math.inf
# a fixed limit, so that the size refusals do not depend on this machine's memory
LIMIT = "2e9"


@pytest.fixture(scope="module")
def ctx():
    """Small valid objects the probes spoil one parameter of (built once: a few seconds)."""
    system = geardyn.reference_system(contact="geometric")
    pair = system.pair
    record = mesh_stiffness(pair, points_per_mesh=20)
    other = GearPair(Gear(30, 2e-3, 0.02), Gear(60, 2e-3, 0.02))
    fs = 51200.0
    t = np.arange(int(0.2 * fs)) / fs
    x = np.sin(2 * np.pi * 690.0 * t) + 0.1 * np.sin(2 * np.pi * 30.0 * t)
    response = simulate(system, 0.01, stiffness=record, settle=0.0)
    rig_fs = 25600.0
    rig_t = np.arange(int(rig_fs)) / rig_fs  # a 23/46 rig's mesh line at 766 Hz, 1 s
    rig_x = np.sin(2 * np.pi * 766.0 * rig_t) + 0.01 * np.sin(2 * np.pi * 733.0 * rig_t)
    return SimpleNamespace(system=system, pair=pair, pinion=pair.pinion, record=record,
                           rig_fs=rig_fs, rig_t=rig_t, rig_x=rig_x,
                           other_record=mesh_stiffness(other, points_per_mesh=20),
                           gear_fault_record=mesh_stiffness(
                               pair, points_per_mesh=8, revolutions=1,
                               faults=[MissingTooth(gear="gear", tooth=3)]),
                           x=x, fs=fs, response=response)


def _gear(**kw):
    return Gear(**{"teeth": 23, "module": 2e-3, "face_width": 20e-3, **kw})


def _sys(c, **kw):
    return simulate(dataclasses.replace(c.system, **kw), 0.01, stiffness=c.record, settle=0.0)


# (id, call(ctx), text the message must contain: the parameter)
API = [
    # --- geometry: Gear, Material, GearPair and their methods
    ("teeth-too-few", lambda c: _gear(teeth=4), "teeth"),
    ("teeth-fraction", lambda c: _gear(teeth=23.5), "teeth"),
    ("teeth-text", lambda c: _gear(teeth="23"), "teeth"),
    ("teeth-bool", lambda c: _gear(teeth=True), "teeth"),
    ("teeth-huge", lambda c: _gear(teeth=10**6), "teeth"),
    ("module-zero", lambda c: _gear(module=0.0), "module"),
    ("module-1e-300", lambda c: _gear(module=1e-300), "module"),
    ("module-nan", lambda c: _gear(module=NAN), "module"),
    ("module-inf", lambda c: _gear(module=INF), "module"),
    ("module-text", lambda c: _gear(module="2e-3"), "module"),
    ("module-metres-as-mm", lambda c: _gear(module=2.0), "module"),
    ("face-width-negative", lambda c: _gear(face_width=-1e-3), "face_width"),
    ("face-width-1e-300", lambda c: _gear(face_width=1e-300), "face_width"),
    ("pressure-angle-50", lambda c: _gear(pressure_angle_deg=50.0), "pressure_angle_deg"),
    ("pressure-angle-radians", lambda c: _gear(pressure_angle_deg=0.349), "pressure_angle_deg"),
    ("profile-shift-3", lambda c: _gear(profile_shift=3.0), "profile_shift"),
    ("profile-shift-root-below-0", lambda c: _gear(teeth=5, profile_shift=-1.9), "profile_shift"),
    ("addendum-zero", lambda c: _gear(addendum_coef=0.0), "addendum_coef"),
    ("dedendum-below-addendum", lambda c: _gear(dedendum_coef=0.5), "dedendum_coef"),
    ("tip-radius-negative", lambda c: _gear(tip_radius_coef=-0.1), "tip_radius_coef"),
    ("tip-radius-beyond-full-round", lambda c: _gear(tip_radius_coef=1.0), "tip_radius_coef"),
    ("bore-beyond-root", lambda c: _gear(bore_radius=1.0), "bore_radius"),
    ("material-text", lambda c: _gear(material="steel"), "material"),
    ("youngs-zero", lambda c: Material(0.0, 0.3, 7850.0), "youngs_modulus"),
    ("poisson-half", lambda c: Material(206e9, 0.5, 7850.0), "poisson_ratio"),
    ("density-negative", lambda c: Material(206e9, 0.3, -1.0), "density"),
    ("pair-of-text", lambda c: GearPair(c.pinion, "gear"), "gear"),
    ("pair-modules-differ", lambda c: GearPair(c.pinion, _gear(teeth=84, module=3e-3)), "module"),
    ("centre-distance-too-small", lambda c: GearPair(c.pinion, c.pair.gear, center_distance=0.1),
     "center_distance"),
    ("centre-distance-nan", lambda c: GearPair(c.pinion, c.pair.gear, center_distance=NAN),
     "center_distance"),
    ("thickness-at-text-radius", lambda c: c.pinion.tooth_thickness("0.023"), "radius"),
    ("profile-3-points", lambda c: c.pinion.tooth_profile(points=3), "points"),
    ("half-thickness-nan", lambda c: c.pinion.half_thickness(NAN), "y"),
    # --- stiffness: mesh_stiffness, tooth_compliance
    ("mesh-stiffness-of-a-gear", lambda c: mesh_stiffness(c.pinion), "pair"),
    ("mesh-stiffness-of-text", lambda c: mesh_stiffness("23/84"), "pair"),
    ("revolutions-zero", lambda c: mesh_stiffness(c.pair, revolutions=0), "revolutions"),
    ("revolutions-fraction", lambda c: mesh_stiffness(c.pair, revolutions=1.5), "revolutions"),
    ("revolutions-million", lambda c: mesh_stiffness(c.pair, revolutions=10**6), "revolutions"),
    ("points-per-mesh-2", lambda c: mesh_stiffness(c.pair, points_per_mesh=2), "points_per_mesh"),
    ("points-per-mesh-text", lambda c: mesh_stiffness(c.pair, points_per_mesh="200"),
     "points_per_mesh"),
    ("tvms-too-big-for-memory", lambda c: mesh_stiffness(c.pair, revolutions=100_000,
                                                          points_per_mesh=1_000_000),
     "revolutions"),
    ("tvms-100000-by-100000", lambda c: mesh_stiffness(c.pair, revolutions=100_000,
                                                        points_per_mesh=100_000),
     "points_per_mesh"),
    ("root-unknown", lambda c: mesh_stiffness(c.pair, root="fillet"), "root"),
    ("elasticity-unknown", lambda c: mesh_stiffness(c.pair, elasticity="3d"), "elasticity"),
    ("model-unknown", lambda c: mesh_stiffness(c.pair, model="bem"), "model"),
    ("extension-gap-negative", lambda c: mesh_stiffness(c.pair, extension_gap=-1e-6),
     "extension_gap"),
    ("extension-gap-1-m", lambda c: mesh_stiffness(c.pair, extension_gap=1.0), "extension_gap"),
    ("faults-text", lambda c: mesh_stiffness(c.pair, faults="missing"), "faults"),
    ("faults-list-of-text", lambda c: mesh_stiffness(c.pair, faults=["crack:pinion:0"]),
     "faults[0]"),
    ("faults-dict", lambda c: mesh_stiffness(c.pair, faults=[{"type": "crack"}]), "faults[0]"),
    ("faults-number", lambda c: mesh_stiffness(c.pair, faults=3), "faults"),
    ("fault-tooth-beyond-pinion", lambda c: mesh_stiffness(c.pair, faults=[MissingTooth(tooth=23)]),
     "tooth"),
    ("fault-tooth-beyond-gear", lambda c: mesh_stiffness(
        c.pair, faults=[MissingTooth(gear="gear", tooth=84)]), "tooth"),
    ("gear-fault-never-meshes", lambda c: mesh_stiffness(
        c.pair, revolutions=1, points_per_mesh=8, faults=[MissingTooth(gear="gear", tooth=40)]),
     "revolutions"),
    ("faults-with-simplified-root", lambda c: mesh_stiffness(c.pair, root="simplified",
                                                              faults=[RootCrack()]), "root"),
    ("compliance-radius-text", lambda c: tooth_compliance(c.pinion, "0.023"), "contact_radius"),
    ("compliance-radius-below-form", lambda c: tooth_compliance(c.pinion, 0.001),
     "contact_radius"),
    ("compliance-radius-nan", lambda c: tooth_compliance(c.pinion, [0.023, NAN]),
     "contact_radius"),
    ("compliance-radius-complex", lambda c: tooth_compliance(c.pinion, np.array([0.023 + 1j])),
     "contact_radius"),
    ("compliance-radius-bool", lambda c: tooth_compliance(c.pinion, np.array([True])),
     "contact_radius"),
    ("compliance-of-a-pair", lambda c: tooth_compliance(c.pair, 0.023), "gear"),
    ("compliance-gauss-1", lambda c: tooth_compliance(c.pinion, 0.023, gauss_points=1),
     "gauss_points"),
    ("compliance-faults-text", lambda c: tooth_compliance(c.pinion, 0.023, faults="crack"),
     "faults"),
    # --- faults
    ("crack-depth-negative", lambda c: RootCrack(depth=-1e-3), "depth"),
    ("crack-depth-nan", lambda c: RootCrack(depth=NAN), "depth"),
    ("crack-angle-100", lambda c: RootCrack(angle_deg=100.0), "angle_deg"),
    ("crack-start-2", lambda c: RootCrack(start=2.0), "start"),
    ("crack-on-a-wheel", lambda c: RootCrack(gear="wheel"), "gear"),
    ("crack-tooth-negative", lambda c: RootCrack(tooth=-1), "tooth"),
    ("crack-9-mm-through-the-tooth", lambda c: check_faults(c.pair, [RootCrack(depth=9e-3)]),
     "depth"),
    ("crack-face-length-beyond-face", lambda c: check_faults(c.pair, [RootCrack(face_length=0.03)]),
     "face_length"),
    ("pit-length-zero", lambda c: SurfacePit(length=0.0), "length"),
    ("pit-wider-than-face", lambda c: check_faults(c.pair, [SurfacePit(width=0.03)]), "width"),
    ("pit-20-mm-long", lambda c: check_faults(c.pair, [SurfacePit(length=20e-3)]), "length"),
    ("pit-deeper-than-tooth", lambda c: check_faults(c.pair, [SurfacePit(depth=5e-3)]), "depth"),
    ("pit-above-the-tip", lambda c: check_faults(c.pair, [SurfacePit(center_radius=0.03)]),
     "center_radius"),
    ("missing-tooth-fraction", lambda c: MissingTooth(tooth=1.5), "tooth"),
    ("fault-listed-twice", lambda c: check_faults(c.pair, [MissingTooth(), MissingTooth()]),
     "fault"),
    ("parse-fault-unknown-kind", lambda c: parse_fault("rust:pinion:0"), "rust"),
    ("parse-fault-tooth-text", lambda c: parse_fault("crack:pinion:x"), "tooth"),
    ("parse-fault-unknown-key", lambda c: parse_fault("crack:pinion:0:depht=1e-3"), "depht"),
    # --- dynamics: simulate, simulate_batch, GearSystem, Response
    ("simulate-text-system", lambda c: simulate("reference", 0.01), "system"),
    ("duration-zero", lambda c: simulate(c.system, 0.0, stiffness=c.record), "duration"),
    ("duration-negative", lambda c: simulate(c.system, -1.0, stiffness=c.record), "duration"),
    ("duration-nan", lambda c: simulate(c.system, NAN, stiffness=c.record), "duration"),
    ("duration-text", lambda c: simulate(c.system, "0.1", stiffness=c.record), "duration"),
    ("duration-a-day", lambda c: simulate(c.system, 86400.0, stiffness=c.record), "duration"),
    ("duration-too-big-for-memory", lambda c: simulate(c.system, 3600.0, stiffness=c.record),
     "duration"),
    ("fs-zero", lambda c: simulate(c.system, 0.01, fs=0.0, stiffness=c.record), "fs"),
    ("fs-inf", lambda c: simulate(c.system, 0.01, fs=INF, stiffness=c.record), "fs"),
    ("settle-negative", lambda c: simulate(c.system, 0.01, settle=-1.0, stiffness=c.record),
     "settle"),
    ("anti-alias-no", lambda c: simulate(c.system, 0.01, anti_alias="no", stiffness=c.record),
     "anti_alias"),
    ("anti-alias-zero", lambda c: simulate(c.system, 0.01, anti_alias=0, stiffness=c.record),
     "anti_alias"),
    ("simulate-faults-text", lambda c: simulate(c.system, 0.01, faults="missing"), "faults"),
    ("simulate-stiffness-text", lambda c: simulate(c.system, 0.01, stiffness="abc"), "stiffness"),
    ("simulate-record-of-another-pair", lambda c: simulate(c.system, 0.01,
                                                           stiffness=c.other_record), "stiffness"),
    ("simulate-faults-beside-a-healthy-record", lambda c: simulate(
        c.system, 0.01, stiffness=c.record, faults=[MissingTooth()]), "faults"),
    ("simulate-gear-fault-record-not-hunting", lambda c: simulate(
        c.system, 0.01, stiffness=c.gear_fault_record), "stiffness.revolutions"),
    ("time-step-unstable", lambda c: simulate(c.system, 0.01, stiffness=c.record, time_step=1e-3),
     "time_step"),
    ("initial-state-shape", lambda c: simulate(c.system, 0.01, stiffness=c.record,
                                               initial_state=np.zeros(6)), "initial_state"),
    ("batch-empty", lambda c: simulate_batch([], 0.01), "systems"),
    ("batch-records-count", lambda c: simulate_batch([c.system, c.system], 0.01,
                                                     stiffness=[c.record]), "stiffness"),
    ("batch-workers-zero", lambda c: simulate_batch([c.system], 0.01, stiffness=c.record,
                                                    settle=0.0, workers=0), "workers"),
    ("pinion-mass-negative", lambda c: _sys(c, pinion_mass=-1.0), "pinion_mass"),
    ("mesh-damping-2", lambda c: _sys(c, mesh_damping_ratio=2.0), "mesh_damping_ratio"),
    ("friction-negative", lambda c: _sys(c, friction_coefficient=-0.1), "friction_coefficient"),
    ("speed-zero", lambda c: _sys(c, pinion_speed_rpm=0.0), "pinion_speed_rpm"),
    ("torque-nan", lambda c: _sys(c, pinion_torque=NAN), "pinion_torque"),
    ("contact-unknown", lambda c: _sys(c, contact="soft"), "contact"),
    ("bearing-stiffness-text", lambda c: _sys(c, bearing_stiffness="stiff"), "bearing_stiffness"),
    ("backlash-negative", lambda c: _sys(c, backlash=-1e-6), "backlash"),
    ("reference-system-unknown-key", lambda c: geardyn.reference_system(mass=1.0), "mass"),
    ("signal-location-moon", lambda c: c.response.signal(location="moon"), "location"),
    ("signal-quantity-jerk", lambda c: c.response.signal(quantity="jerk"), "quantity"),
    ("signal-direction-nan", lambda c: c.response.signal(direction_deg=NAN), "direction_deg"),
    # --- signals
    ("spectrum-nan-sample", lambda c: sg.spectrum(np.r_[c.x, NAN], c.fs), "signal"),
    ("spectrum-text", lambda c: sg.spectrum("abc", c.fs), "signal"),
    ("spectrum-2d", lambda c: sg.spectrum(np.ones((2, 100)), c.fs), "signal"),
    ("spectrum-fs-zero", lambda c: sg.spectrum(c.x, 0.0), "fs"),
    ("spectrum-window-unknown", lambda c: sg.spectrum(c.x, c.fs, window="hamming2"), "window"),
    ("spectrum-nfft-short", lambda c: sg.spectrum(c.x, c.fs, nfft=10), "nfft"),
    ("spectrum-nfft-1e11", lambda c: sg.spectrum(c.x, c.fs, nfft=10**11), "nfft"),
    ("tsa-points-1e10", lambda c: sg.tsa(c.x, c.fs, shaft_frequency_hz=30.0, teeth=23,
                                         points_per_rev=10**10), "points_per_rev"),
    ("tsa-no-speed", lambda c: sg.tsa(c.x, c.fs, teeth=23), "shaft_frequency_hz"),
    ("tsa-speed-negative", lambda c: sg.tsa(c.x, c.fs, shaft_frequency_hz=-30.0, teeth=23),
     "shaft_frequency_hz"),
    ("tsa-teeth-zero", lambda c: sg.tsa(c.x, c.fs, shaft_frequency_hz=30.0, teeth=0), "teeth"),
    ("tsa-shorter-than-a-revolution", lambda c: sg.tsa(c.x[:100], c.fs, shaft_frequency_hz=30.0,
                                                       teeth=23), "signal"),
    ("sidebands-above-nyquist", lambda c: sg.sidebands(c.x, c.fs, mesh_frequency_hz=1e6,
                                                       shaft_frequency_hz=30.0), "fs"),
    ("noise-snr-text", lambda c: sg.add_noise(c.x, "20", 0), "snr_db"),
    # --- found by the field-wise fuzz (every field x nan, inf, 0, -1, 1e300, 1e-300, text,
    #     None, bool, list, complex, dict, array)
    ("root-as-array", lambda c: mesh_stiffness(c.pair, root=np.array(["a", "b"])), "root"),
    ("fault-gear-as-array", lambda c: RootCrack(gear=np.array(["pinion", "gear"])), "gear"),
    ("spectrum-db-yes", lambda c: sg.spectrum(c.x, c.fs, db="yes"), "db"),
    ("envelope-band-below-resolution", lambda c: sg.envelope_spectrum(c.x, 1e300,
                                                                      (2000.0, 8000.0)), "band"),
    ("iso-of-a-gear", lambda c: geardyn.iso6336.method_b(c.pinion), "pair"),
    ("plot-tooth-of-text", lambda c: geardyn.plot_tooth("z23"), "gear"),
    ("plot-tvms-of-a-response", lambda c: geardyn.plot_mesh_stiffness(c.response), "ms"),
    ("signal-direction-1e300", lambda c: c.response.signal(direction_deg=1e300), "direction_deg"),
    ("pit-centre-1e300", lambda c: check_faults(c.pair, [SurfacePit(center_radius=1e300)]),
     "center_radius"),
    ("crack-depth-end-through", lambda c: check_faults(c.pair, [RootCrack(depth_end=1.0)]),
     "depth_end"),
    ("torque-1e9", lambda c: _sys(c, pinion_torque=1e9), "pinion_torque"),
    ("pinion-mass-1e-300", lambda c: _sys(c, pinion_mass=1e-300), "pinion_mass"),
    ("gear-inertia-1e-300", lambda c: _sys(c, gear_inertia=1e-300), "gear_inertia"),
    ("bearing-stiffness-1e300", lambda c: _sys(c, bearing_stiffness=1e300), "bearing_stiffness"),
    ("fs-1e-300", lambda c: simulate(c.system, 0.01, fs=1e-300, stiffness=c.record), "fs"),
    ("time-step-1e-300", lambda c: simulate(c.system, 0.01, stiffness=c.record, time_step=1e-300),
     "time_step"),
    ("duration-below-one-sample", lambda c: simulate(c.system, 1e-300, stiffness=c.record),
     "duration"),
    ("bore-1e-300", lambda c: _gear(bore_radius=1e-300), "bore_radius"),
    ("housing-undamped", lambda c: dataclasses.replace(c.response, system=dataclasses.replace(
        c.system, housing=Housing(20.0, mount_frequency_hz=300.0, damping_ratio=0.0))).signal(
        location="housing"), "damping_ratio"),
    ("default-settle-of-a-frozen-mesh", lambda c: simulate(dataclasses.replace(
        c.system, pinion_speed_rpm=1e-6), 0.01, stiffness=c.record), "settle"),
    # --- issue 17's surface (gear errors, the measurement chain, calibration, compare) and
    #     issue 15's integrator, probed on the integrated product
    ("errors-runout-negative", lambda c: geardyn.GearErrors(pinion_runout=-1e-6),
     "pinion_runout"),
    ("errors-runout-nan", lambda c: geardyn.GearErrors(gear_runout=NAN), "gear_runout"),
    ("errors-phase-text", lambda c: geardyn.GearErrors(gear_runout_phase_deg="90"),
     "gear_runout_phase_deg"),
    ("errors-pitch-a-number", lambda c: geardyn.GearErrors(pinion_pitch=1e-6), "pinion_pitch"),
    ("errors-pitch-5-of-23-teeth", lambda c: geardyn.reference_system(
        errors=geardyn.GearErrors(pinion_pitch=[1e-6] * 5)), "pinion_pitch"),
    ("errors-pitch-1-mm", lambda c: geardyn.GearErrors(gear_pitch=[1e-3]), "gear_pitch[0]"),
    ("errors-as-a-dict", lambda c: geardyn.reference_system(errors={"pinion_runout": 1e-6}),
     "errors"),
    ("errors-with-geometric-contact", lambda c: geardyn.reference_system(
        contact="geometric", errors=geardyn.GearErrors(pinion_runout=1e-6)), "contact"),
    ("speed-drift-negative", lambda c: SpeedFluctuation(drift_std=-0.1), "drift_std"),
    ("speed-amplitude-100-percent", lambda c: SpeedFluctuation(periodic_amplitude=1.0),
     "periodic_amplitude"),
    ("speed-time-constant-zero", lambda c: SpeedFluctuation(drift_std=1e-3,
                                                            drift_time_constant=0.0),
     "drift_time_constant"),
    ("tone-negative-frequency", lambda c: ToneLine(-5.0), "frequency_hz"),
    ("tone-level-nan", lambda c: ToneLine(50.0, NAN), "level_db"),
    ("shaft-line-on-a-wheel", lambda c: ShaftLine("wheel"), "shaft"),
    ("shaft-line-order-0", lambda c: ShaftLine("pinion", 0.0), "order"),
    ("noise-band-reversed", lambda c: ColouredNoise(band_hz=(100.0, 10.0)), "band_hz"),
    ("noise-exponent-text", lambda c: ColouredNoise(exponent="pink"), "exponent"),
    ("impulses-rate-zero", lambda c: ImpulsiveNoise(rate_hz=0.0), "rate_hz"),
    ("impulses-critically-damped", lambda c: ImpulsiveNoise(damping_ratio=1.0), "damping_ratio"),
    ("sensor-sensitivity-zero", lambda c: SensorPath(sensitivity=0.0), "sensitivity"),
    ("sensor-quality-factor-0.1", lambda c: SensorPath(quality_factor=0.1), "quality_factor"),
    ("chain-speed-of-wrong-type", lambda c: MeasurementChain(speed=ToneLine()), "speed"),
    ("chain-tones-a-dict", lambda c: MeasurementChain(tones={"frequency_hz": 50.0}), "tones"),
    ("scenario-chain-a-dict", lambda c: geardyn.Scenario(chain={"speed": {}}), "chain"),
    ("scenario-tone-above-nyquist", lambda c: geardyn.Scenario(
        chain=MeasurementChain(tones=[ToneLine(30000.0)])), "chain.tones[0].frequency_hz"),
    ("scenario-pink-floor-from-0-hz", lambda c: geardyn.Scenario(
        chain=MeasurementChain(noise=ColouredNoise(-40.0))), "chain.noise.band_hz[0]"),
    ("apply-chain-angle-shape", lambda c: apply_chain(MeasurementChain(), c.rig_x, c.rig_fs,
                                                      c.rig_t[:10], gear_ratio=2.0),
     "pinion_angle"),
    ("apply-chain-on-silence", lambda c: apply_chain(MeasurementChain(tones=[ToneLine()]),
                                                     np.zeros(100), c.rig_fs, np.arange(100.0),
                                                     gear_ratio=2.0), "signal"),
    ("apply-chain-seed-negative", lambda c: apply_chain(MeasurementChain(), c.rig_x, c.rig_fs,
                                                        c.rig_t, gear_ratio=2.0, seed=-1),
     "seed"),
    ("speed-ratio-negative", lambda c: simulate(c.system, 0.01, stiffness=c.record,
                                                speed_ratio=-np.ones(512)), "speed_ratio"),
    ("speed-ratio-length", lambda c: simulate(c.system, 0.01, stiffness=c.record,
                                              speed_ratio=np.ones(10)), "speed_ratio"),
    ("speed-ratio-nan", lambda c: simulate(c.system, 0.01, stiffness=c.record,
                                           speed_ratio=np.full(512, NAN)), "speed_ratio"),
    ("integrator-unknown", lambda c: simulate(c.system, 0.01, stiffness=c.record,
                                              integrator="euler"), "integrator"),
    ("batch-integrator-unknown", lambda c: simulate_batch([c.system], 0.01, stiffness=c.record,
                                                          integrator="euler"), "integrator"),
    ("stiffness-options-model", lambda c: geardyn.scenario.StiffnessOptions(model="bem"),
     "model"),
    ("calibration-parameter-unknown", lambda c: Parameter("bearing_stifness", 1e7, 1e9),
     "bearing_stifness"),
    ("calibration-bounds-reversed", lambda c: Parameter("mesh_damping_ratio", 0.2, 0.01),
     "high"),
    ("calibration-bound-nan", lambda c: Parameter("mesh_damping_ratio", NAN, 0.1), "low"),
    ("rig-of-text", lambda c: Rig("reference"), "system"),
    ("rig-sensor-direction-nan", lambda c: Rig(c.system, NAN), "sensor_direction_deg"),
    ("calibrate-no-parameters", lambda c: calibrate(c.rig_x, Rig(c.system), [], fs=c.rig_fs),
     "parameters"),
    ("calibrate-parameter-as-text", lambda c: calibrate(c.rig_x, Rig(c.system),
                                                        ["mesh_damping_ratio"], fs=c.rig_fs),
     "parameters"),
    ("line-features-too-short-for-sidebands", lambda c: line_features(c.rig_x[:100], c.rig_fs,
                                                                     766.0, (23, 46)), "signal"),
    ("line-features-teeth-zero", lambda c: line_features(c.rig_x, c.rig_fs, 766.0, (0, 46)),
     "teeth[0]"),
    ("line-features-harmonic-0", lambda c: line_features(c.rig_x, c.rig_fs, 766.0, (23, 46),
                                                         harmonics=(0, 1)), "harmonics[0]"),
    ("line-features-above-nyquist", lambda c: line_features(c.rig_x, c.rig_fs, 20000.0,
                                                            (23, 46)), "frequencies"),
    ("line-features-method-unknown", lambda c: line_features(c.rig_x, c.rig_fs, 766.0, (23, 46),
                                                             method="fft"), "method"),
    ("retention-speed-negative", lambda c: tsa_mesh_retention(c.rig_x, c.rig_fs, -33.3, 23),
     "shaft_frequency_hz"),
    ("compare-teeth-text", lambda c: compare(c.rig_x, c.rig_x, c.rig_fs, c.rig_fs,
                                             teeth=("23", 46), nominal_shaft_hz=33.3), "teeth"),
    ("compare-fs-zero", lambda c: compare(c.rig_x, c.rig_x, 0.0, c.rig_fs, teeth=(23, 46),
                                          nominal_shaft_hz=33.3), "fs"),
]


def _check_message(message: str, named: str) -> None:
    assert "\n" not in message, f"not one line: {message!r}"
    assert named.lower() in message.lower(), f"{named!r} not named in: {message}"
    # the value given: "...; got X", or "unknown option 'X'" for a name that does not exist
    assert "got" in message or "unknown" in message, f"the value given is not shown: {message}"


@pytest.mark.parametrize("call, named", [pytest.param(f, n, id=i) for i, f, n in API])
def test_the_api_refuses_bad_input_naming_the_parameter(ctx, monkeypatch, call, named):
    monkeypatch.setenv("GEARDYN_MAX_MEMORY", LIMIT)
    with pytest.raises(GearDesignError) as caught:
        call(ctx)
    _check_message(str(caught.value), named)


# --- the command line ----------------------------------------------------------------------
@pytest.fixture(scope="module")
def recordings(tmp_path_factory):
    """Measured-file look-alikes (0.2 s of a 690 Hz mesh tone at 51.2 kHz) for `analyze`."""
    folder = tmp_path_factory.mktemp("recordings")
    fs = 51200.0
    t = np.arange(int(0.2 * fs)) / fs
    x = np.sin(2 * np.pi * 690.0 * t) + 0.2 * np.sin(2 * np.pi * 30.0 * t)

    def table(name, header, prefix=b"", encoding="utf-8"):
        rows = "".join(f"{a!r},{b!r}\n" for a, b in zip(t.tolist(), x.tolist(), strict=True))
        (folder / name).write_bytes(prefix + (header + "\n" + rows).encode(encoding))
        return str(folder / name)

    rig_fs = 25600.0  # a 23/46 rig's record for calibrate / compare: its 766 Hz mesh line
    rig_t = np.arange(int(0.5 * rig_fs)) / rig_fs
    rig_x = np.sin(2 * np.pi * 766.0 * rig_t) + 0.01 * np.sin(2 * np.pi * 733.0 * rig_t)
    rows = "".join(f"{a!r},{b!r}\n" for a, b in zip(rig_t.tolist(), rig_x.tolist(), strict=True))
    (folder / "rig.csv").write_text("time,accel\n" + rows)
    (folder / "rig_short.csv").write_text("time,accel\n" + "".join(rows.splitlines(True)[:200]))
    (folder / "rig_no_rate.csv").write_text("accel\n" + "".join(f"{b!r}\n"
                                                                 for b in rig_x.tolist()))
    names = {"ok": table("ok.csv", "time,accel"), "time_time": table("tt.csv", "time,time"),
             "rig": str(folder / "rig.csv"), "rig_short": str(folder / "rig_short.csv"),
             "rig_no_rate": str(folder / "rig_no_rate.csv"),
             "latin1": table("latin1.csv", "temps,accél", encoding="latin-1"),
             "utf16": table("u16.csv", "time,accel", encoding="utf-16")}
    (folder / "cut.nc").write_bytes(b"CDF\x01" + bytes(28))  # a NetCDF-3 header cut at 32 B
    names["cut_nc"] = str(folder / "cut.nc")
    return SimpleNamespace(**names)


def _files(tmp: Path) -> SimpleNamespace:
    (tmp / "a_file").write_text("x")
    (tmp / "ok.toml").write_text("")
    (tmp / "bad_key.toml").write_text("[system]\npinion_mas = 1.0\n")
    (tmp / "long.toml").write_text("[simulation]\nduration = 3600.0\n")
    (tmp / "fine.toml").write_text("[stiffness]\nrevolutions = 100000\npoints_per_mesh = 100000\n")
    (tmp / "unloaded.toml").write_text("[operation]\npinion_torque = 0.0\n")
    (tmp / "latin1.toml").write_bytes("[simulation]\nduration = 0.2 # café\n".encode("latin-1"))
    (tmp / "utf16.toml").write_bytes("[simulation]\nduration = 0.2\n".encode("utf-16"))
    (tmp / "spec.toml").write_text(
        '[dataset]\nname = "probe"\nduration = 0.1\n[[cases]]\nlabel = "healthy"\n')
    spec = '[dataset]\nname = "probe"\nduration = 0.1\n'
    (tmp / "tooth50.toml").write_text(spec + '[[cases]]\nlabel = "m"\n[[cases.faults]]\n'
                                      'type = "missing"\ntooth = [0, 50]\n')
    (tmp / "crack9.toml").write_text(spec + '[[cases]]\nlabel = "c"\n[[cases.faults]]\n'
                                     'type = "crack"\ndepth = [1e-3, 9e-3]\n')
    (tmp / "torque.toml").write_text(spec + "[axes]\npinion_torque = [20.0, 1e9]\n")
    (tmp / "huge.toml").write_text(
        spec + "samples_per_combination = 100000\n[axes]\npinion_torque = "
        '{random = "uniform", low = 5.0, high = 20.0, count = 100000}\n')
    (tmp / "disk.toml").write_text(  # 1e5 samples of an hour at 51.2 kHz: 74 TB of float32
        spec.replace("0.1", "3600.0") + "samples_per_combination = 100000\n")
    # issue 17's tables: [system.errors], [chain.*], [calibration] (the gear0 rig, spoiled)
    rig = (Path(__file__).resolve().parents[2] / "examples" / "gear0_rig.toml").read_text()
    bad_rigs = {
        "rig": rig,
        "rig_no_calibration": rig.split("[calibration]")[0],
        "rig_parameter_typo": rig.replace('"mesh_damping_ratio"', '"mesh_damping_ratoi"'),
        "rig_bounds_reversed": rig.replace("low = 0.01\nhigh = 0.2", "low = 0.2\nhigh = 0.01"),
        "rig_log_bound_negative": rig.replace("low = 100.0\nhigh = 3000.0",
                                              "low = -100.0\nhigh = 3000.0"),
        "rig_samples_negative": rig.replace("samples = 40", "samples = -3"),
        "rig_key_typo": rig.replace("samples = 40", "sampels = 40"),
        "runout_1_mm": "[system.errors]\npinion_runout = 1e-3\n",
        "pitch_2_of_23": "[system.errors]\npinion_pitch = [1e-6, 2e-6]\n",
        "errors_key_typo": "[system.errors]\npinion_runot = 1e-6\n",
        "errors_geometric": '[system]\ncontact = "geometric"\n[system.errors]\n'
                            "pinion_runout = 1e-6\n",
        "drift_negative": "[chain.speed]\ndrift_std = -1.0\n",
        "band_one_edge": "[chain.noise]\nlevel_db = -40.0\nband_hz = [10.0]\n",
        "pink_from_0_hz": "[chain.noise]\nlevel_db = -40.0\n",
        "tone_above_nyquist": "[[chain.tones]]\nfrequency_hz = 30000.0\n",
        "lowpass_order_0": "[chain.sensor]\nlowpass_order = 0\n",
        "chain_speed_number": "[chain]\nspeed = 3\n",
        "chain_table_typo": "[chain.sped]\ndrift_std = 1e-3\n",
        "shaft_line_wheel": '[[chain.shaft_lines]]\nshaft = "wheel"\n',
        "model_bem": '[stiffness]\nmodel = "bem"\n',
        # a gear-tooth fault: the analysis follows the gear (8.2 Hz), 4 of its revolutions
        "gear_missing": '[[faults]]\ntype = "missing"\ngear = "gear"\ntooth = 40\n',
    }
    for name, text in bad_rigs.items():
        (tmp / f"{name}.toml").write_text(text)
    (tmp / "axis_runout.toml").write_text(spec + "[axes]\nerrors.gear_runout = [1e-6, 1e-3]\n")
    (tmp / "axis_ring.toml").write_text(spec + "[axes]\nchain.impulses.ring_hz = [1e3, 3e4]\n")
    (tmp / "base_list.toml").write_text(spec + "[chain.speed]\ndrift_std = [1e-4, 1e-3]\n")
    (tmp / "axis_tones.toml").write_text(spec + "[axes]\nchain.tones.level_db = [-20.0]\n")
    return SimpleNamespace(**{p.stem: str(p) for p in tmp.iterdir()}, dir=str(tmp))


# (id, argv(files), text stderr must contain: the option or parameter)
CLI = [
    ("geometry-teeth-3", lambda f: ["geometry", "--teeth", "3", "--out", f.dir], "teeth"),
    ("geometry-teeth-text", lambda f: ["geometry", "--teeth", "abc"], "--teeth"),
    ("geometry-module-zero", lambda f: ["geometry", "--module-mm", "0", "--out", f.dir], "module"),
    ("geometry-module-nan", lambda f: ["geometry", "--module-mm", "nan", "--out", f.dir], "module"),
    ("geometry-pressure-angle-60", lambda f: ["geometry", "--pressure-angle-deg", "60", "--out",
                                              f.dir], "pressure_angle_deg"),
    ("geometry-shift-5", lambda f: ["geometry", "--shift", "5", "--out", f.dir], "profile_shift"),
    ("geometry-points-2", lambda f: ["geometry", "--points", "2", "--out", f.dir], "points"),
    ("geometry-out-xyz", lambda f: ["geometry", "--out", f.dir + "/g.xyz"], "--out"),
    ("geometry-out-under-a-file", lambda f: ["geometry", "--out", f.a_file + "/g.png"], "--out"),
    ("geometry-csv-txt", lambda f: ["geometry", "--out", f.dir, "--csv", f.dir + "/p.txt"],
     "--csv"),
    ("geometry-gear-with-mate-options", lambda f: ["geometry", "--gear", "--gear-teeth", "3",
                                                   "--gear-shift", "9", "--out", f.dir],
     "--gear-teeth"),
    ("geometry-gear-with-centre-distance", lambda f: ["geometry", "--gear", "--center-distance-mm",
                                                      "1", "--out", f.dir], "--center-distance-mm"),
    ("geometry-centre-distance-1-mm", lambda f: ["geometry", "--center-distance-mm", "1", "--out",
                                                 f.dir], "center_distance"),
    ("tvms-name-escapes", lambda f: ["tvms", "--name", "../../escaped", "--out", f.dir], "--name"),
    ("tvms-name-empty", lambda f: ["tvms", "--name", "", "--out", f.dir], "--name"),
    ("tvms-name-hidden", lambda f: ["tvms", "--name", ".hidden", "--out", f.dir], "--name"),
    ("tvms-name-absolute", lambda f: ["tvms", "--name", "/tmp/x", "--out", f.dir], "--name"),
    ("tvms-out-is-a-file", lambda f: ["tvms", "--out", f.a_file], "--out"),
    ("tvms-out-under-a-file", lambda f: ["tvms", "--out", f.a_file + "/sub"], "--out"),
    ("tvms-revolutions-zero", lambda f: ["tvms", "-r", "0", "--out", f.dir], "revolutions"),
    ("tvms-cli-too-big-for-memory", lambda f: ["tvms", "-r", "100000", "-n", "1000000", "--out",
                                           f.dir], "revolutions"),
    ("tvms-points-2", lambda f: ["tvms", "-n", "2", "--out", f.dir], "points_per_mesh"),
    ("tvms-points-text", lambda f: ["tvms", "-n", "many", "--out", f.dir], "--points-per-mesh"),
    ("tvms-root-unknown", lambda f: ["tvms", "--root", "fillet", "--out", f.dir], "root"),
    ("tvms-elasticity-unknown", lambda f: ["tvms", "--elasticity", "3d", "--out", f.dir],
     "elasticity"),
    ("tvms-fault-unknown-kind", lambda f: ["tvms", "--fault", "rust:pinion:0", "--out", f.dir],
     "rust"),
    ("tvms-fault-tooth-99", lambda f: ["tvms", "--fault", "missing:pinion:99", "--out", f.dir],
     "tooth"),
    ("tvms-gear-fault-never-meshes", lambda f: ["tvms", "--fault", "missing:gear:40", "-r", "1",
                                                "-n", "8", "--out", f.dir], "revolutions"),
    ("tvms-config-missing", lambda f: ["tvms", "--config", f.dir + "/nope.toml", "--out", f.dir],
     "nope.toml"),
    ("tvms-config-typo", lambda f: ["tvms", "--config", f.bad_key, "--out", f.dir], "pinion_mas"),
    ("simulate-config-missing", lambda f: ["simulate", f.dir + "/nope.toml", "--out", f.dir],
     "nope.toml"),
    ("simulate-duration-nan", lambda f: ["simulate", f.ok, "--duration", "nan", "--out", f.dir],
     "--duration"),
    ("simulate-duration-negative", lambda f: ["simulate", f.ok, "--duration", "-1", "--out",
                                              f.dir], "--duration"),
    ("simulate-duration-too-short", lambda f: ["simulate", f.ok, "--duration", "0.05", "--out",
                                               f.dir], "--duration"),
    ("simulate-fs-zero", lambda f: ["simulate", f.ok, "--fs", "0", "--out", f.dir], "--fs"),
    ("simulate-out-is-a-file", lambda f: ["simulate", f.ok, "--out", f.a_file], "--out"),
    ("simulate-same-stem-twice", lambda f: ["simulate", f.ok, f.ok, "--out", f.dir], "configs"),
    ("simulate-config-typo", lambda f: ["simulate", f.bad_key, "--out", f.dir], "pinion_mas"),
    ("simulate-unloaded", lambda f: ["simulate", f.unloaded, "--out", f.dir], "pinion_torque"),
    ("simulate-latin-1-config", lambda f: ["simulate", f.latin1, "--out", f.dir], "UTF-8"),
    ("simulate-utf-16-config", lambda f: ["simulate", f.utf16, "--out", f.dir], "UTF-16"),
    ("tvms-latin-1-config", lambda f: ["tvms", "--config", f.latin1, "--out", f.dir], "latin1"),
    ("dataset-latin-1-spec", lambda f: ["dataset", f.latin1, "--out", f.dir + "/s"], "UTF-8"),
    ("simulate-an-hour", lambda f: ["simulate", f.long, "--out", f.dir, "--no-plots"],
     "duration"),
    ("simulate-stiffness-too-fine", lambda f: ["simulate", f.fine, "--out", f.dir, "--no-plots"],
     "revolutions"),
    ("demo-duration-nan", lambda f: ["demo", "--duration", "nan", "--out", f.dir], "--duration"),
    ("demo-out-is-a-file", lambda f: ["demo", "--out", f.a_file], "--out"),
    ("dataset-spec-missing", lambda f: ["dataset", f.dir + "/nope.toml", "--out", f.dir + "/s"],
     "nope.toml"),
    ("dataset-dask-remote", lambda f: ["dataset", f.spec, "--out", f.dir + "/s", "--dask",
                                       "remote"], "--dask"),
    ("dataset-scheduler-and-dask", lambda f: ["dataset", f.spec, "--out", f.dir + "/s",
                                              "--dask", "local", "--scheduler", "tcp://h:1"],
     "--scheduler"),
    ("dataset-workers-zero", lambda f: ["dataset", f.spec, "--out", f.dir + "/s", "-j", "0"],
     "--workers"),
    ("dataset-tooth-50-of-23", lambda f: ["dataset", f.tooth50, "--out", f.dir + "/s"],
     "tooth"),
    ("dataset-crack-9-mm", lambda f: ["dataset", f.crack9, "--out", f.dir + "/s"], "depth"),
    ("dataset-torque-1e9", lambda f: ["dataset", f.torque, "--out", f.dir + "/s"],
     "pinion_torque"),
    ("dataset-1e10-samples", lambda f: ["dataset", f.huge, "--out", f.dir + "/s"],
     "samples_per_combination"),
    ("dataset-74-tb-store", lambda f: ["dataset", f.disk, "--out", f.dir + "/s"], "--out"),
    ("dataset-out-under-a-file", lambda f: ["dataset", f.spec, "--out", f.a_file + "/s.zarr"],
     "--out"),
    # analyze: measured files (readers of issue 14), options that contradict the file
    ("analyze-fs-disagrees-with-time-column", lambda f: ["analyze", f.rec.ok, "--shaft-hz", "30",
                                                         "--teeth", "23", "--fs", "20000"],
     "--fs"),
    ("analyze-time-time-header", lambda f: ["analyze", f.rec.time_time, "--shaft-hz", "30",
                                            "--teeth", "23"], "time"),
    ("analyze-tacho-and-shaft-hz", lambda f: ["analyze", f.rec.ok, "--shaft-hz", "30", "--teeth",
                                              "23", "--tacho", "accel"], "--tacho"),
    ("analyze-latin-1-csv", lambda f: ["analyze", f.rec.latin1, "--shaft-hz", "30", "--teeth",
                                       "23", "--fs", "51200"], "encoding"),
    ("analyze-utf-16-csv", lambda f: ["analyze", f.rec.utf16, "--shaft-hz", "30", "--teeth",
                                      "23", "--fs", "51200"], "u16.csv"),
    ("analyze-nc-cut-to-32-bytes", lambda f: ["analyze", f.rec.cut_nc], "cut.nc"),
    ("analyze-out-is-a-file", lambda f: ["analyze", f.rec.ok, "--shaft-hz", "30", "--teeth", "23",
                                         "--out", f.a_file], "--out"),
    ("analyze-file-missing", lambda f: ["analyze", f.dir + "/nope.csv"], "nope.csv"),
    # issue 17's commands and tables, issue 12's --model and cache
    ("calibrate-rig-without-calibration", lambda f: ["calibrate", f.rec.rig, "--config",
                                                     f.rig_no_calibration], "[calibration]"),
    ("calibrate-parameter-typo", lambda f: ["calibrate", f.rec.rig, "--config",
                                            f.rig_parameter_typo], "calibration.parameters[6]"),
    ("calibrate-bounds-reversed", lambda f: ["calibrate", f.rec.rig, "--config",
                                             f.rig_bounds_reversed], "high must be > low"),
    ("calibrate-log-bound-negative", lambda f: ["calibrate", f.rec.rig, "--config",
                                                f.rig_log_bound_negative], "low > 0"),
    ("calibrate-samples-negative", lambda f: ["calibrate", f.rec.rig, "--config",
                                              f.rig_samples_negative], "calibration.samples"),
    ("calibrate-key-typo", lambda f: ["calibrate", f.rec.rig, "--config", f.rig_key_typo],
     "sampels"),
    ("calibrate-config-missing", lambda f: ["calibrate", f.rec.rig, "--config",
                                            f.dir + "/nope.toml"], "nope.toml"),
    ("calibrate-measured-missing", lambda f: ["calibrate", f.dir + "/nope.mat", "--config",
                                              f.rig], "nope.mat"),
    ("calibrate-channel-unknown", lambda f: ["calibrate", f.rec.rig, "--config", f.rig,
                                             "--channel", "Data9"], "Data9"),
    ("calibrate-fs-nan", lambda f: ["calibrate", f.rec.rig_no_rate, "--config", f.rig, "--fs",
                                    "nan"], "--fs"),
    ("calibrate-fs-zero", lambda f: ["calibrate", f.rec.rig_no_rate, "--config", f.rig, "--fs",
                                     "0"], "--fs"),
    ("calibrate-no-rate", lambda f: ["calibrate", f.rec.rig_no_rate, "--config", f.rig], "fs"),
    ("calibrate-record-too-short", lambda f: ["calibrate", f.rec.rig_short, "--config", f.rig],
     "revolutions"),
    ("calibrate-out-is-a-file", lambda f: ["calibrate", f.rec.rig, "--config", f.rig, "--out",
                                           f.a_file], "--out"),
    ("calibrate-max-evaluations-zero", lambda f: ["calibrate", f.rec.rig, "--config", f.rig,
                                                  "--max-evaluations", "0"],
     "--max-evaluations"),
    ("compare-measured-missing", lambda f: ["compare", f.dir + "/nope.mat", f.rig], "nope.mat"),
    ("compare-simulated-missing", lambda f: ["compare", f.rec.rig, f.dir + "/nope.nc"],
     "nope.nc"),
    ("compare-duration-nan", lambda f: ["compare", f.rec.rig, f.rig, "--duration", "nan"],
     "--duration"),
    ("compare-duration-zero", lambda f: ["compare", f.rec.rig, f.rig, "--duration", "0"],
     "--duration"),
    ("compare-rpm-nan", lambda f: ["compare", f.rec.rig, f.rig, "--rpm", "nan"], "--rpm"),
    ("compare-rpm-zero", lambda f: ["compare", f.rec.rig, f.rig, "--rpm", "0"], "--rpm"),
    ("compare-teeth-zero", lambda f: ["compare", f.rec.rig, f.rig, "--teeth", "0"], "--teeth"),
    ("compare-signal-without-teeth", lambda f: ["compare", f.rec.rig, f.rec.rig, "--rpm",
                                                "2000"], "--teeth"),
    ("compare-bad-rig", lambda f: ["compare", f.rec.rig, f.runout_1_mm], "pinion_runout"),
    ("compare-out-is-a-file", lambda f: ["compare", f.rec.rig, f.rig, "--out", f.a_file],
     "--out"),
    ("compare-channel-unknown", lambda f: ["compare", f.rec.rig, f.rig, "--channel", "Data9"],
     "Data9"),
    ("simulate-runout-1-mm", lambda f: ["simulate", f.runout_1_mm, "--out", f.dir],
     "system.errors"),
    ("simulate-pitch-2-of-23-teeth", lambda f: ["simulate", f.pitch_2_of_23, "--out", f.dir],
     "pinion_pitch"),
    ("simulate-errors-key-typo", lambda f: ["simulate", f.errors_key_typo, "--out", f.dir],
     "pinion_runot"),
    ("simulate-errors-geometric", lambda f: ["simulate", f.errors_geometric, "--out", f.dir],
     "contact"),
    ("simulate-drift-negative", lambda f: ["simulate", f.drift_negative, "--out", f.dir],
     "drift_std"),
    ("simulate-band-one-edge", lambda f: ["simulate", f.band_one_edge, "--out", f.dir],
     "band_hz"),
    ("simulate-pink-floor-from-0-hz", lambda f: ["simulate", f.pink_from_0_hz, "--out", f.dir],
     "chain.noise.band_hz[0]"),
    ("simulate-tone-above-nyquist", lambda f: ["simulate", f.tone_above_nyquist, "--out", f.dir],
     "chain.tones[0].frequency_hz"),
    ("simulate-lowpass-order-0", lambda f: ["simulate", f.lowpass_order_0, "--out", f.dir],
     "lowpass_order"),
    ("simulate-chain-speed-a-number", lambda f: ["simulate", f.chain_speed_number, "--out",
                                                 f.dir], "chain.speed"),
    ("simulate-chain-table-typo", lambda f: ["simulate", f.chain_table_typo, "--out", f.dir],
     "chain.sped"),
    ("simulate-shaft-line-on-a-wheel", lambda f: ["simulate", f.shaft_line_wheel, "--out",
                                                  f.dir], "shaft"),
    ("simulate-stiffness-model-bem", lambda f: ["simulate", f.model_bem, "--out", f.dir],
     "stiffness.model"),
    ("simulate-gear-fault-duration-for-the-pinion", lambda f: [
        "simulate", f.gear_missing, "--duration", "0.2", "--out", f.dir], "--duration"),
    ("simulate-model-bem", lambda f: ["simulate", f.ok, "--model", "bem", "--out", f.dir],
     "--model"),
    ("tvms-model-bem", lambda f: ["tvms", "--model", "bem", "--out", f.dir], "model"),
    ("tvms-config-model-bem", lambda f: ["tvms", "--config", f.model_bem, "--out", f.dir],
     "stiffness.model"),
    ("demo-model-bem", lambda f: ["demo", "--model", "bem", "--out", f.dir], "model"),
    ("dataset-runout-axis-1-mm", lambda f: ["dataset", f.axis_runout, "--out", f.dir + "/s"],
     "axes.errors.gear_runout"),
    ("dataset-ring-axis-above-nyquist", lambda f: ["dataset", f.axis_ring, "--out",
                                                   f.dir + "/s"], "chain.impulses.ring_hz"),
    ("dataset-chain-base-list", lambda f: ["dataset", f.base_list, "--out", f.dir + "/s"],
     "[axes] chain.speed.drift_std"),
    ("dataset-chain-tones-axis", lambda f: ["dataset", f.axis_tones, "--out", f.dir + "/s"],
     "axes.chain.tones.level_db"),
    ("dataset-pink-floor-from-0-hz", lambda f: ["dataset", f.pink_from_0_hz, "--out",
                                                f.dir + "/s"], "chain.noise.band_hz[0]"),
    ("cache-folder-under-a-file", lambda f: ["cache"], "GEARDYN_CACHE_DIR"),
    ("cache-clear-folder-under-a-file", lambda f: ["cache", "--clear"], "GEARDYN_CACHE_DIR"),
    ("unknown-command", lambda f: ["simulat"], "simulat"),
    ("unknown-option", lambda f: ["tvms", "--revolution", "2"], "--revolution"),
]


@pytest.mark.parametrize("argv, named", [pytest.param(a, n, id=i) for i, a, n in CLI])
def test_the_cli_exits_2_with_one_line_naming_the_option(tmp_path, monkeypatch, capsys, recordings,
                                                         argv, named):
    from geardyn.cli import main

    monkeypatch.setenv("GEARDYN_MAX_MEMORY", LIMIT)
    monkeypatch.setenv("GEARDYN_CACHE_DIR", str(tmp_path / "a_file"))  # cache-* rows
    monkeypatch.chdir(tmp_path)
    files = _files(tmp_path)
    files.rec = recordings
    before = set(os.listdir(tmp_path))
    assert main(argv(files)) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    # warnings (the reference rig's foundation-fit note) are lines of their own
    errors = [line for line in lines if not line.startswith("geardyn: warning: ")]
    assert len(errors) == 1, f"not one line: {lines!r}"
    err = errors[0]
    assert err.startswith("geardyn: error: "), err
    assert named.lower() in err.lower(), f"{named!r} not named in: {err}"
    assert set(os.listdir(tmp_path)) == before  # refused before writing anything
    assert not (tmp_path.parent.parent / "escaped.csv").exists()


def test_the_probe_covers_at_least_100_inputs_across_api_and_cli():
    # issue 13 asks for >= 100 bad inputs across the API and the CLI
    assert len(API) + len(CLI) >= 100
    assert len({i for i, _, _ in API} | {i for i, _, _ in CLI}) == len(API) + len(CLI)
