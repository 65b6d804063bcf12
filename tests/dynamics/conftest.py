"""Fixtures for the dynamics tests: the reference system and synthetic mesh-stiffness records.

The synthetic records are duck-typed ``MeshStiffness`` look-alikes built here from the
roll-angle kinematics of docs/architecture.md, so the closed-form checks do not depend on the
stiffness stage: a constant stiffness (one or two pairs at fixed load shares) and a rectangular
single/double-contact wave with its per-pair positions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from geardyn.dynamics.model import reference_system


@dataclass(frozen=True)
class SyntheticStiffness:
    angle: np.ndarray
    total: np.ndarray
    pair_stiffness: np.ndarray
    pair_position: np.ndarray
    revolutions: int = 1
    faults: tuple = ()


def rectangular_wave(pair, k_pair=2.0e8, points_per_mesh=64, missing_pinion_tooth=None,
                     revolutions=1):
    """Pairs of constant stiffness ``k_pair`` [N/m] in contact along the roll-angle kinematics.

    Pair k (pinion tooth k mod z_p) sits at s_k = s_start + R_bp (theta - 2 pi k / z_p) and is
    in contact while s_start <= s_k < s_end; one or two pairs, so k_m alternates k_pair and
    2 k_pair. ``missing_pinion_tooth`` removes every pair of that tooth (a zero-stiffness gap
    where it would carry alone).
    """
    z_p = pair.pinion.teeth
    r_bp = pair.pinion.base_radius
    n = points_per_mesh * z_p * revolutions
    angle = np.arange(n) * (2 * math.pi * revolutions / n)
    s_start, s_end = pair.contact_start_position, pair.contact_end_position
    n_pairs = z_p * revolutions
    slots_k = np.zeros((3, n))
    slots_s = np.full((3, n), np.nan)
    filled = np.zeros(n, dtype=int)
    for k in range(-2, n_pairs):  # pairs that entered before angle 0 are still in contact
        s = s_start + r_bp * (angle - 2 * math.pi * k / z_p)
        on = (s >= s_start) & (s < s_end)
        if missing_pinion_tooth is not None and k % z_p == missing_pinion_tooth:
            continue
        idx = np.flatnonzero(on)
        slots_k[filled[idx], idx] = k_pair
        slots_s[filled[idx], idx] = s[idx]
        filled[idx] += 1
    return SyntheticStiffness(angle, slots_k.sum(axis=0), slots_k, slots_s, revolutions)


def constant_stiffness(pair, k=3.0e8, n=256, position=None):
    """One pair of constant stiffness ``k`` [N/m] at a fixed contact ``position`` [m from T1]."""
    s = pair.pitch_point_position + 1e-3 if position is None else position
    angle = np.arange(n) * (2 * math.pi / n)
    return SyntheticStiffness(angle, np.full(n, k), np.full((1, n), k), np.full((1, n), s))


@pytest.fixture(scope="session")
def system():
    """The reference rig in the geometric contact model (F = k_m(t) y on [A, E]): the model
    whose closed forms and measured figures the verification tests check; the synthetic
    records above (fixed positions, rectangular waves) belong to it."""
    return reference_system(contact="geometric")  # not the default (extended) any more


@pytest.fixture(scope="session")
def extended_system():
    """The reference rig with extended (corner) contact."""
    return reference_system(contact="extended")


@pytest.fixture(scope="session")
def tables():
    """The synthetic table builders (conftest is not importable under --import-mode=importlib)."""
    from types import SimpleNamespace

    return SimpleNamespace(rectangular_wave=rectangular_wave, constant_stiffness=constant_stiffness,
                           SyntheticStiffness=SyntheticStiffness)
