"""`geardyn geometry`: derived quantities of a gear or pair, a PNG of the tooth, the profile CSV."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import typer

from geardyn._errors import GearDesignError
from geardyn.cli._app import QUIET_OPTION, app, make_console


def _csv_path(csv: Path) -> Path:
    """The profile CSV of ``--csv``: a .csv file, or a folder (an existing one, or no suffix)."""
    from geardyn.cli._paths import output_folder

    if csv.is_dir() or not csv.suffix:
        return output_folder(csv, "--csv", create=False) / "profile.csv"
    if csv.suffix.lower() != ".csv":
        raise GearDesignError(f"--csv must be a .csv file or a folder; got {str(csv)!r}")
    output_folder(csv.parent, "--csv", create=False)
    return csv


def _gear_rows(gear):
    """(quantity, unit, value) rows of one gear, in display units."""
    mm = 1e3
    return [
        ("teeth", "-", f"{gear.teeth}"),
        ("profile shift x", "-", f"{gear.profile_shift:g}"),
        ("cutter tip radius coef rho*", "-", f"{gear.tip_radius_coef:g}"),
        ("pitch radius", "mm", f"{gear.pitch_radius * mm:.4f}"),
        ("base radius", "mm", f"{gear.base_radius * mm:.4f}"),
        ("root radius", "mm", f"{gear.root_radius * mm:.4f}"),
        ("form radius (fillet/involute)", "mm", f"{gear.form_radius * mm:.4f}"),
        ("tip radius", "mm", f"{gear.tip_radius * mm:.4f}"),
        ("undercut", "-", "yes" if gear.undercut else "no"),
        ("tooth thickness on pitch circle", "mm",
         f"{gear.tooth_thickness(gear.pitch_radius) * mm:.4f}"),
        ("tooth thickness on tip circle", "mm",
         f"{gear.tooth_thickness(gear.tip_radius) * mm:.4f}"),
        ("root half angle theta_f", "deg", f"{math.degrees(gear.root_half_angle):.4f}"),
        ("root section y", "mm", f"{gear.root_section_y * mm:.4f}"),
        ("fillet arc length", "mm", f"{gear.fillet_length * mm:.4f}"),
        ("rim (bore) radius", "mm", f"{gear.rim_radius * mm:.4f}"),
    ]


def _pair_rows(pair):
    mm = 1e3
    return [
        ("centre distance", "mm", f"{pair.center_distance * mm:.4f}"),
        ("working pressure angle", "deg", f"{math.degrees(pair.working_pressure_angle):.4f}"),
        ("contact ratio", "-", f"{pair.contact_ratio:.4f}"),
        ("gear ratio", "-", f"{pair.gear_ratio:.4f}"),
        ("base pitch", "mm", f"{pair.base_pitch * mm:.4f}"),
        ("line of action T1T2", "mm", f"{pair.line_of_action_length * mm:.4f}"),
        ("contact start, from T1", "mm", f"{pair.contact_start_position * mm:.4f}"),
        ("pitch point, from T1", "mm", f"{pair.pitch_point_position * mm:.4f}"),
        ("contact end, from T1", "mm", f"{pair.contact_end_position * mm:.4f}"),
        ("pinion active profile radii", "mm",
         "{:.4f} .. {:.4f}".format(*(r * mm for r in pair.pinion_active_radii))),
        ("gear active profile radii", "mm",
         "{:.4f} .. {:.4f}".format(*(r * mm for r in pair.gear_active_radii))),
    ]


@app.command("geometry")
def geometry(
    teeth: int = typer.Option(
        23, "--teeth", "-z", help="Teeth of the pinion (or of the gear with --gear)."),
    gear_teeth: int | None = typer.Option(
        None, "--gear-teeth", help="Teeth of the mating gear (pair; default 84)."),
    module_mm: float = typer.Option(2.0, "--module-mm", "-m", help="Module [mm]."),
    face_width_mm: float = typer.Option(20.0, "--face-width-mm", help="Face width [mm]."),
    pressure_angle_deg: float = typer.Option(
        20.0, "--pressure-angle-deg", help="Pressure angle [deg]."),
    shift: float = typer.Option(0.0, "--shift", "-x", help="Profile shift coefficient (pinion)."),
    gear_shift: float | None = typer.Option(
        None, "--gear-shift", help="Profile shift coefficient of the gear (pair; default 0)."),
    tip_radius_coef: float = typer.Option(
        0.38, "--tip-radius-coef", help="Cutter tip radius / module."),
    addendum_coef: float = typer.Option(1.0, "--addendum-coef", help="Addendum coefficient h_a*."),
    dedendum_coef: float = typer.Option(
        1.25, "--dedendum-coef", help="Dedendum coefficient h_a* + c*."),
    center_distance_mm: float | None = typer.Option(
        None, "--center-distance-mm", help="Centre distance [mm] (default: tight mesh)."),
    pair: bool = typer.Option(True, "--pair/--gear", help="A meshing pair (default) or one gear."),
    out: Path = typer.Option(  # noqa: B008
        Path("tooth.png"), "--out", "-o",
        help="Figure of the tooth: a .png/.svg/.pdf file, or a folder (then FOLDER/tooth.png)."),
    csv: Path | None = typer.Option(  # noqa: B008
        None, "--csv", help="Also write the flank profile to this .csv file (or FOLDER/profile"
        ".csv); a pair writes STEM_pinion.csv and STEM_gear.csv."),
    points: int = typer.Option(400, "--points", help="Points along one flank (plot and CSV)."),
    quiet: bool = QUIET_OPTION,
) -> None:
    """Derived geometry of a rack-cut spur gear or pair, a PNG of the tooth, the profile as CSV.

    Defaults: the seed's reference pair, 23/84 teeth, m = 2 mm, 20 deg, face width 20 mm, ISO 53
    rack (h_a* = 1, c* = 0.25, rho* = 0.38). The table lists radii, form (fillet/involute junction)
    radii, undercut, thicknesses, and for a pair the centre distance, working pressure angle,
    contact ratio and active-profile radii. The PNG shows the fillet (red) and involute (blue)
    with the root, base, form, pitch and tip circles.

    Examples:

        geardyn geometry

        geardyn geometry --gear --teeth 12 --out z12.png --csv z12.csv

        geardyn geometry --teeth 17 --shift 0.3 --gear-teeth 40 --gear-shift 0.2
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from rich.table import Table

    from geardyn.cli._paths import figure_path, output_folder
    from geardyn.geometry import Gear, GearPair
    from geardyn.plots.geometry import plot_tooth

    console = make_console(quiet)
    if not pair:  # options of the mate would be silently ignored for one gear
        given = [f"{option} {value:g}" for option, value in (
            ("--gear-teeth", gear_teeth), ("--gear-shift", gear_shift),
            ("--center-distance-mm", center_distance_mm)) if value is not None]
        if given:
            raise GearDesignError(
                f"--gear describes one gear: --gear-teeth, --gear-shift and --center-distance-mm "
                f"belong to a pair (drop --gear); got {', '.join(given)}")
    out = figure_path(out, "tooth.png")  # refused before any work
    csv = None if csv is None else _csv_path(csv)
    common: dict[str, Any] = dict(module=module_mm * 1e-3, face_width=face_width_mm * 1e-3,
                  pressure_angle_deg=pressure_angle_deg, addendum_coef=addendum_coef,
                  dedendum_coef=dedendum_coef, tip_radius_coef=tip_radius_coef)
    pinion = Gear(teeth, profile_shift=shift, **common)
    gears = {"pinion" if pair else "gear": pinion}
    if pair:
        mate = Gear(84 if gear_teeth is None else gear_teeth,
                    profile_shift=0.0 if gear_shift is None else gear_shift, **common)
        mesh = GearPair(pinion, mate, center_distance=None if center_distance_mm is None
                        else center_distance_mm * 1e-3)
        gears["gear"] = mate
    table = Table(title="gear geometry", title_justify="left")
    table.add_column("quantity")
    table.add_column("unit")
    for name in gears:
        table.add_column(name, justify="right")
    for rows in zip(*(_gear_rows(g) for g in gears.values()), strict=True):
        table.add_row(rows[0][0], rows[0][1], *(row[2] for row in rows))
    console.print(table)
    if pair:
        mesh_table = Table(title="mesh", title_justify="left")
        for column in ("quantity", "unit", "value"):
            mesh_table.add_column(column, justify="right" if column == "value" else "left")
        for row in _pair_rows(mesh):
            mesh_table.add_row(*row)
        console.print(mesh_table)

    fig, axes = plt.subplots(1, len(gears), figsize=(6.0 * len(gears), 5.2), layout="constrained",
                             squeeze=False)
    for ax, (name, gear) in zip(axes[0], gears.items(), strict=True):
        plot_tooth(gear, ax=ax, points=points)
        ax.set_title(f"{name}: {ax.get_title()}", fontsize=10)
    output_folder(out.parent)
    fig.savefig(out, dpi=150)
    plt.close(fig)
    console.print(f"tooth figure: {out}")
    if csv is not None:
        output_folder(csv.parent, "--csv")
        for name, gear in gears.items():
            path = csv if not pair else csv.with_name(f"{csv.stem}_{name}{csv.suffix or '.csv'}")
            gear.tooth_profile(points=points).to_csv(path)
            console.print(f"{name} profile: {path}")
