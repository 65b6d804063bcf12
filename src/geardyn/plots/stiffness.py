"""Figures of the mesh stiffness: total and per-pair TVMS with contact zones and faulted teeth."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from geardyn._validate import require_instance
from geardyn.geometry.spec import Gear
from geardyn.stiffness.tvms import MeshStiffness

if TYPE_CHECKING:  # matplotlib is imported when a figure is drawn
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure, SubFigure

__all__ = ["plot_mesh_stiffness", "plot_stiffness_models", "plot_tooth_compliance"]

_ZONE_COLOURS = {0: "#f4b6b6", 1: "#ffffff", 2: "#dde8f4", 3: "#c3d6ec"}


def _pair_runs(ms):
    """(angle indices, slot indices, label) of each pair's contiguous contact period."""
    occupied = ms.pinion_tooth >= 0
    slots, steps = np.nonzero(occupied)
    keys = ms.pinion_tooth[slots, steps].astype(np.int64) * 1_000_003 + ms.gear_tooth[slots, steps]
    order = np.lexsort((steps, keys))
    slots, steps, keys = slots[order], steps[order], keys[order]
    # a new run where the key changes or the pair leaves and comes back (next revolution)
    new = np.concatenate([[True], (np.diff(keys) != 0) | (np.diff(steps) > 1)])
    bounds = np.flatnonzero(np.concatenate([new, [True]]))
    for a, b in zip(bounds[:-1], bounds[1:], strict=True):
        yield steps[a:b], slots[a:b], (int(ms.pinion_tooth[slots[a], steps[a]]),
                                      int(ms.gear_tooth[slots[a], steps[a]]))


def _zones(ax, angle, pairs, to_x):
    """Shade the angle ranges by number of pairs carrying load (0 red, 1 white, 2 blue)."""
    change = np.flatnonzero(np.diff(pairs)) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [len(pairs)]])
    step = angle[1] - angle[0] if len(angle) > 1 else 1.0
    for a, b in zip(starts, ends, strict=True):
        colour = _ZONE_COLOURS.get(int(pairs[a]), "#a9c4e4")
        if colour != "#ffffff":
            ax.axvspan(to_x(angle[a] - step / 2), to_x(angle[b - 1] + step / 2), color=colour,
                       lw=0, zorder=0)


def plot_mesh_stiffness(ms: MeshStiffness, healthy: MeshStiffness | None = None, *,
                        ax: Axes | None = None, per_pair: bool = True,
                        angle_unit: str = "deg", title: str | None = None):
    """Plot a TVMS: total, each tooth pair's curve, single/double contact zones, faulted teeth.

    Parameters
    ----------
    ms : MeshStiffness
        The (possibly faulted) mesh stiffness.
    healthy : MeshStiffness, optional
        A healthy reference on the same angle grid, drawn dashed underneath.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure otherwise.
    per_pair : bool
        Draw each pair's stiffness over its contact period (thin lines).
    angle_unit : {"deg", "rad", "mesh"}
        x axis: pinion angle in degrees, radians, or mesh periods (2 pi / z_p).
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Background: blue where two pairs carry the load (darker for three), white for one, red
    where none does (a missing tooth). A faulted tooth's contact periods are marked by a bar
    along the top with its name.

    Examples
    --------
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> pair = geardyn.GearPair(pinion, geardyn.Gear(teeth=84, module=2e-3, face_width=20e-3))
    >>> healthy = geardyn.mesh_stiffness(pair, points_per_mesh=50)
    >>> cracked = geardyn.mesh_stiffness(pair, faults=[geardyn.RootCrack(gear="pinion", tooth=0)],
    ...                                  points_per_mesh=50)
    >>> fig = geardyn.plot_mesh_stiffness(cracked, healthy=healthy)
    >>> len(fig.axes) >= 1
    True
    """
    require_instance("ms", ms, MeshStiffness, "a geardyn.MeshStiffness")
    if healthy is not None:
        require_instance("healthy", healthy, MeshStiffness, "a geardyn.MeshStiffness or None")
    import matplotlib.pyplot as plt

    from geardyn._validate import require_choice

    require_choice("angle_unit", angle_unit, ("deg", "rad", "mesh"))
    scale = {"deg": 180.0 / np.pi, "rad": 1.0, "mesh": 1.0 / ms.mesh_period_angle}[angle_unit]
    label = {"deg": "pinion angle [deg]", "rad": "pinion angle [rad]",
             "mesh": "pinion angle [mesh periods]"}[angle_unit]

    def to_x(a):
        return np.asarray(a) * scale

    fig: Figure | SubFigure  # the SubFigure that holds ``ax``, if it is in one

    if ax is None:
        fig, ax = plt.subplots(figsize=(10, 4.2), layout="constrained")
    else:
        fig = ax.figure
    x = to_x(ms.angle)
    _zones(ax, ms.angle, ms.pairs_in_contact, to_x)
    if per_pair:
        for steps, slots, (p_tooth, _) in _pair_runs(ms):
            ax.plot(x[steps], ms.pair_stiffness[slots, steps] / 1e8, lw=0.8,
                    color="#4c72b0" if p_tooth % 2 == 0 else "#55a868", alpha=0.8, zorder=2)
    if healthy is not None:
        ax.plot(to_x(healthy.angle), healthy.total / 1e8, color="0.45", ls="--", lw=1.2,
                label="healthy total", zorder=3)
    faulty = bool(ms.faults)
    ax.plot(x, ms.total / 1e8, color="#c44e52" if faulty else "k", lw=1.6,
            label="faulted total" if faulty else "total", zorder=4)

    # faulted teeth: a bar over each contact period of the tooth, labelled once per period
    top = max(float(ms.total.max()), float(healthy.total.max()) if healthy is not None else 0.0)
    marked = set()
    for fault in ms.faults:
        teeth = ms.pinion_tooth if fault.gear == "pinion" else ms.gear_tooth
        if (fault.gear, fault.tooth) in marked:
            continue
        marked.add((fault.gear, fault.tooth))
        hit = (teeth == fault.tooth).any(axis=0)
        change = np.flatnonzero(np.diff(np.concatenate([[0], hit.astype(int), [0]])))
        level = top / 1e8 * (1.04 + 0.05 * (len(marked) - 1))
        names = ", ".join(type(f).__name__ for f in ms.faults
                          if (f.gear, f.tooth) == (fault.gear, fault.tooth))
        for a, b in zip(change[::2], change[1::2], strict=True):
            ax.plot([x[a], x[b - 1]], [level, level], color="#8c1c13", lw=3, solid_capstyle="butt")
            ax.annotate(f"{fault.gear} tooth {fault.tooth}: {names}", (x[a], level),
                        xytext=(0, 3), textcoords="offset points", fontsize=8, color="#8c1c13")
    ax.set_xlim(x[0], x[-1] + (x[1] - x[0] if len(x) > 1 else 0))
    ax.set_ylim(0, top / 1e8 * (1.12 + 0.05 * max(len(marked) - 1, 0)))
    ax.set_xlabel(label)
    ax.set_ylabel("mesh stiffness [1e8 N/m]")
    from matplotlib.patches import Patch

    handles, _ = ax.get_legend_handles_labels()
    handles += [Patch(color=_ZONE_COLOURS[2], label="two pairs"),
                Patch(facecolor="white", edgecolor="0.7", label="one pair")]
    if (ms.pairs_in_contact == 0).any():
        handles.append(Patch(color=_ZONE_COLOURS[0], label="no contact"))
    ax.legend(handles=handles, loc="lower right", fontsize=8, ncol=2, framealpha=0.9)
    pair = ms.pair
    ax.set_title(title or f"TVMS {pair.pinion.teeth}/{pair.gear.teeth}, root={ms.root}, "
                 f"mean {ms.mean:.4g} N/m, eps = {pair.contact_ratio:.3f}", fontsize=10)
    return fig


def plot_tooth_compliance(gear: Gear, *, roots: tuple[str, ...] = ("trochoid", "simplified"),
                          points: int = 120, elasticity: str = "plane_strain",
                          ax: Axes | None = None):
    """Plot the compliance terms of one tooth along its involute, for each root model.

    Parameters
    ----------
    gear : Gear
    roots : sequence of {"trochoid", "simplified"}
        Root models to draw (solid, then dashed).
    points : int
        Contact radii from the form radius to the tip.
    elasticity : {"plane_strain", "plane_stress"}
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
        Bending, shear, axial, foundation and total [m/N] against the contact radius [mm].

    Examples
    --------
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> from geardyn.plots import plot_tooth_compliance
    >>> fig = plot_tooth_compliance(pinion, points=40)
    >>> len(fig.axes) >= 1
    True
    """
    require_instance("gear", gear, Gear, "a geardyn.Gear")
    import matplotlib.pyplot as plt

    from geardyn.stiffness.potential_energy import tooth_compliance

    fig: Figure | SubFigure  # the SubFigure that holds ``ax``, if it is in one

    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 4.2), layout="constrained")
    else:
        fig = ax.figure
    radius = np.linspace(gear.form_radius, gear.tip_radius, points)
    colours = {"bending": "#4c72b0", "shear": "#55a868", "axial": "#8172b2",
               "foundation": "#c44e52", "total": "k"}
    for style, root in zip(("-", "--", ":"), roots, strict=False):
        c = tooth_compliance(gear, radius, root=root, elasticity=elasticity)
        for term, colour in colours.items():
            ax.plot(radius * 1e3, getattr(c, term) * 1e9, style, color=colour, lw=1.3,
                    label=f"{term} ({root})")
    ax.set_xlabel("contact radius [mm]")
    ax.set_ylabel("compliance [1e-9 m/N]")
    ax.set_title(f"Tooth compliance, z = {gear.teeth}, m = {gear.module * 1e3:g} mm, "
                 f"{elasticity.replace('_', ' ')}", fontsize=10)
    ax.legend(fontsize=7, ncol=2)
    return fig


_MODEL_COLOURS = ("k", "#c44e52", "#4c72b0", "#55a868")


def plot_stiffness_models(records, *, ax=None, mesh_periods: float | None = 3.0,
                          per_pair: bool = True, title: str | None = None):
    """Overlay the TVMS of several stiffness models (e.g. ``{"PE": ms_pe, "FE": ms_fe}``).

    Parameters
    ----------
    records : Mapping[str, MeshStiffness]
        Records of the same pair; the first sets the contact zones of the background.
    ax : matplotlib.axes.Axes, optional
    mesh_periods : float or None
        Pinion rotation shown, in mesh periods 2 pi / z_p from angle 0 (None: the whole record).
    per_pair : bool
        Each pair's stiffness, thin, in its model's colour.
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
        Each model's total with its max / min / mean in the legend.

    Examples
    --------
    >>> from geardyn import Gear, GearPair, mesh_stiffness
    >>> from geardyn.plots import plot_stiffness_models
    >>> pair = GearPair(Gear(23, 2e-3, 20e-3, bore_radius=10e-3),
    ...                 Gear(84, 2e-3, 20e-3, bore_radius=20e-3))
    >>> pe = mesh_stiffness(pair, points_per_mesh=40)
    >>> fig = plot_stiffness_models({"PE": pe}, mesh_periods=2)
    >>> [float(x) for x in fig.axes[0].get_xlim()]  # pinion angle in mesh periods
    [0.0, 2.0]
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    items = list(records.items())
    if not items:
        from geardyn._errors import GearDesignError

        raise GearDesignError("records must hold at least one MeshStiffness; got none")
    first = items[0][1]
    period = first.mesh_period_angle
    end = first.angle[-1] + period if mesh_periods is None else mesh_periods * period
    if ax is None:
        fig, ax = plt.subplots(figsize=(10, 4.2), layout="constrained")
    else:
        fig = ax.figure
    show = first.angle < end

    def to_x(a):
        return np.asarray(a) / period

    _zones(ax, first.angle[show], first.pairs_in_contact[show], to_x)
    top = 0.0
    for (name, ms), colour in zip(items, _MODEL_COLOURS * 4, strict=False):
        sel = ms.angle < end
        x = to_x(ms.angle[sel])
        if per_pair:
            k = np.where(ms.pair_gap == 0, ms.pair_stiffness, np.nan)[:, sel]
            k = np.where(k > 0, k, np.nan)
            ax.plot(x, k.T / 1e8, color=colour, lw=0.7, alpha=0.45, zorder=2)
        ax.plot(x, ms.total[sel] / 1e8, color=colour, lw=1.6, zorder=4,
                label=f"{name}: max {ms.total.max():.3g}, min {ms.total.min():.3g}, "
                      f"mean {ms.mean:.3g} N/m")
        top = max(top, float(ms.total.max()))
    ax.set_xlim(0.0, float(to_x(end)))
    ax.set_ylim(0.0, 1.15 * top / 1e8)
    ax.set_xlabel("pinion angle [mesh periods]")
    ax.set_ylabel("mesh stiffness [1e8 N/m]")
    handles, _ = ax.get_legend_handles_labels()
    handles += [Patch(color=_ZONE_COLOURS[2], label="two pairs"),
                Patch(facecolor="white", edgecolor="0.7", label="one pair")]
    ax.legend(handles=handles, loc="lower right", fontsize=8, framealpha=0.9)
    pair = first.pair
    ax.set_title(title or f"TVMS {pair.pinion.teeth}/{pair.gear.teeth} by stiffness model "
                 f"(thin: each pair's stiffness)", fontsize=10)
    return fig

