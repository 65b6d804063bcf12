"""Figure of the rack-cut tooth: fillet and involute marked, with its characteristic circles."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from geardyn._validate import require_instance
from geardyn.geometry.spec import Gear

if TYPE_CHECKING:  # matplotlib is imported when a figure is drawn
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure, SubFigure

__all__ = ["plot_tooth"]

_FILLET_COLOUR = "#c0392b"
_INVOLUTE_COLOUR = "#1f4e9c"
_CIRCLES = (  # (attribute, label, line style)
    ("root_radius", "root", "-"),
    ("base_radius", "base", "--"),
    ("form_radius", "form", ":"),
    ("pitch_radius", "pitch", "-."),
    ("tip_radius", "tip", "-"),
)


def plot_tooth(gear: Gear, *, ax: Axes | None = None, points: int = 400, circles: bool = True,
               title: str | None = None):
    """Draw one tooth of ``gear`` in tooth coordinates [mm], both flanks, circles labelled.

    Parameters
    ----------
    gear : geardyn.Gear
        The gear whose tooth is drawn.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure otherwise.
    points : int
        Points along one flank (fillet + involute).
    circles : bool
        Draw the root, base, form, pitch and tip circles over the tooth's angular pitch.
    title : str, optional
        Defaults to a summary of the gear (z, m, x, rho*).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on. Axes in mm: x = distance from the tooth centre line, y = along it
        from the gear centre. Fillet (trochoid) red, involute blue, form point marked.

    Examples
    --------
    >>> import geardyn
    >>> pinion = geardyn.Gear(teeth=23, module=2e-3, face_width=20e-3, bore_radius=10e-3)
    >>> fig = geardyn.plot_tooth(pinion)
    >>> fig.axes[0].get_xlabel()
    'x: distance from the tooth centre line [mm]'
    """
    require_instance("gear", gear, Gear, "a geardyn.Gear")
    import matplotlib.pyplot as plt

    from geardyn.geometry import FILLET, INVOLUTE

    fig: Figure | SubFigure  # the SubFigure that holds ``ax``, if it is in one

    if ax is None:
        fig, ax = plt.subplots(figsize=(6.0, 5.2), layout="constrained")
    else:
        fig = ax.figure
    profile = gear.tooth_profile(points=points)
    mm = 1e3
    half_pitch = np.pi / gear.teeth
    for side in (1.0, -1.0):
        fillet = profile.segment == FILLET
        involute = np.flatnonzero(profile.segment == INVOLUTE)
        # join the involute to the form point so that the flank is drawn without a gap
        involute = np.r_[involute[0] - 1, involute]
        ax.plot(side * profile.x[fillet] * mm, profile.y[fillet] * mm, color=_FILLET_COLOUR,
                lw=2.0, label="fillet (trochoid)" if side > 0 else None)
        ax.plot(side * profile.x[involute] * mm, profile.y[involute] * mm, color=_INVOLUTE_COLOUR,
                lw=2.0, label="involute" if side > 0 else None)
        # root circle from the fillet start to the middle of the space
        angle = np.linspace(gear.root_half_angle, half_pitch, 40)
        ax.plot(side * gear.root_radius * np.sin(angle) * mm,
                gear.root_radius * np.cos(angle) * mm, color="0.25", lw=2.0)
    tip_angle = gear.half_angle(gear.tip_radius)
    angle = np.linspace(-tip_angle, tip_angle, 40)
    ax.plot(gear.tip_radius * np.sin(angle) * mm, gear.tip_radius * np.cos(angle) * mm,
            color="0.25", lw=2.0)
    xf, yf = gear.form_point
    ax.plot([xf * mm, -xf * mm], [yf * mm, yf * mm], "o", color="k", ms=4, label="form point")
    if circles:
        angle = np.linspace(-1.15 * half_pitch, 1.15 * half_pitch, 200)
        previous = -np.inf
        for attribute, label, style in sorted(_CIRCLES, key=lambda c: getattr(gear, c[0])):
            radius = getattr(gear, attribute)
            ax.plot(radius * np.sin(angle) * mm, radius * np.cos(angle) * mm, style, color="0.55",
                    lw=0.8)
            # stagger labels of circles closer than 0.12 m (form and base circles often are)
            lift = 7 if radius - previous < 0.12 * gear.module else 0
            previous = radius
            ax.annotate(f"{label} {radius * mm:.3f}", (radius * np.sin(angle[-1]) * mm,
                        radius * np.cos(angle[-1]) * mm), fontsize=7, color="0.35",
                        xytext=(3, lift), textcoords="offset points", va="center")
    ax.axvline(0.0, color="0.8", lw=0.6, zorder=0)
    ax.set_aspect("equal")
    ax.set_xlabel("x: distance from the tooth centre line [mm]")
    ax.set_ylabel("y: along the centre line from the gear centre [mm]")
    low = gear.root_radius * np.cos(1.15 * half_pitch) * mm
    ax.set_ylim(low - 0.15 * gear.module * mm, (gear.tip_radius + 0.3 * gear.module) * mm)
    if circles and gear.base_radius < gear.root_radius:
        # the involute's base circle lies inside the root circle (large z): say so, out of view
        ax.text(0.99, 0.01, f"base circle {gear.base_radius * mm:.3f} mm: inside the root circle",
                transform=ax.transAxes, ha="right", va="bottom", fontsize=7, color="0.35")
    width = gear.root_radius * np.sin(1.15 * half_pitch) * mm
    ax.set_xlim(-width, width * (1.55 if circles else 1.05))
    if title is None:
        title = (f"z = {gear.teeth}, m = {gear.module * mm:g} mm, x = {gear.profile_shift:g}, "
                 f"rho* = {gear.tip_radius_coef:g}" + (" (undercut)" if gear.undercut else ""))
    ax.set_title(title, fontsize=10)
    ax.legend(loc="upper left", fontsize=8, framealpha=0.9)
    return fig
