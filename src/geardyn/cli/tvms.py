"""`geardyn tvms`: the time-varying mesh stiffness of a pair, to CSV and a figure."""

from __future__ import annotations

from pathlib import Path

import typer

from geardyn.cli._app import QUIET_OPTION, app, make_console


def _summary(console, ms, healthy, iso) -> None:
    from rich.table import Table

    table = Table(title=f"TVMS {ms.pair.pinion.teeth}/{ms.pair.gear.teeth}, model={ms.model}, "
                  f"root={ms.root}, {ms.elasticity}")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_column("ISO 6336-1 B", justify="right")
    table.add_row("contact ratio", f"{ms.pair.contact_ratio:.4f}", "")
    table.add_row("max k_m [N/m]", f"{ms.total.max():.4g}", "")
    table.add_row("min k_m [N/m]", f"{ms.total.min():.4g}", "")
    table.add_row("mean k_m [N/m]", f"{ms.mean:.4g}", f"c_gamma b = {iso.mesh_stiffness:.4g}")
    table.add_row("max single pair [N/m]", f"{ms.pair_stiffness.max():.4g}",
                  f"c' b = {iso.single_pair_stiffness:.4g}")
    if healthy is not None:
        table.add_row("healthy mean [N/m]", f"{healthy.mean:.4g}", "")
        table.add_row("min / healthy min", f"{ms.total.min() / healthy.total.min():.4f}", "")
    console.print(table)


@app.command()
def tvms(
    config: Path | None = typer.Option(
        None, "--config", "-c",
        help="TOML config: its gears, faults and [stiffness] table (default: the reference rig)."),
    fault: list[str] = typer.Option(
        [], "--fault", "-f",
        help="A fault 'kind:gear:tooth[:key=value,...]', e.g. crack:pinion:0:depth=1e-3 "
        "(repeatable)."),
    out: Path = typer.Option(Path("."), "--out", "-o", help="Folder to write into (created)."),
    name: str = typer.Option("tvms", "--name", help="Stem of the files written."),
    points_per_mesh: int | None = typer.Option(
        None, "--points-per-mesh", "-n", help="Angle steps per mesh period (default 200)."),
    revolutions: int | None = typer.Option(
        None, "--revolutions", "-r",
        help="Pinion revolutions (default: the config's [stiffness] revolutions, else the "
             "faults' period: 1, or the hunting period for a gear-tooth fault)."),
    root: str | None = typer.Option(
        None, "--root",
        help="'trochoid' (the real fillet, default) or 'simplified' (tooth from the base circle)."),
    elasticity: str = typer.Option(
        "plane_strain", "--elasticity", help="'plane_strain' (default) or 'plane_stress'."),
    model: str | None = typer.Option(
        None, "--model",
        help="Stiffness model: 'pe' (potential energy, independent pairs: the seed's, default) "
        "or 'fe' (plane FE of each whole gear, coupled load sharing; first build ~30 s, then "
        "cached)."),
    plot: bool = typer.Option(True, "--plot/--no-plot", help="Write the PNG figure."),
    quiet: bool = QUIET_OPTION,
) -> None:
    """Compute the TVMS of a gear pair and write OUT/NAME.csv and OUT/NAME.png.

    The CSV has one row per pinion angle: angle [rad], total [N/m], pairs_in_contact, and per
    slot (0 = the pair nearest the end of the line of action) pair_stiffness_j [N/m],
    pair_position_j [m], pinion_tooth_j, gear_tooth_j. The figure shows the single- and
    double-contact zones, each pair's curve and, with faults, the healthy TVMS beneath and
    the faulted teeth's contact periods.

    Examples:

        geardyn tvms --out runs

        geardyn tvms --fault crack:pinion:0:depth=1e-3 --fault pit:pinion:5 --out runs

        geardyn tvms --root simplified --name simplified --out runs

        geardyn tvms --model fe --name fe --out runs
    """
    from geardyn.cli._paths import output_file, output_folder
    from geardyn.config import SimulationConfig, load_simulation_config
    from geardyn.faults import parse_fault
    from geardyn.stiffness import iso6336
    from geardyn.stiffness.tvms import mesh_stiffness

    console = make_console(quiet)
    output_folder(out, create=False)  # refused before any work
    csv_path, png_path = output_file(out, name, ".csv"), output_file(out, name, ".png")
    cfg = load_simulation_config(config) if config is not None else SimulationConfig()
    pair = cfg.build_pair()
    faults = cfg.build_faults() + tuple(parse_fault(text) for text in fault)
    options = dict(cfg.stiffness)
    if points_per_mesh is not None:
        options["points_per_mesh"] = points_per_mesh
    if root is not None:
        options["root"] = root
    if revolutions is not None:  # the option wins over the config's [stiffness] revolutions
        options["revolutions"] = revolutions
    options["elasticity"] = elasticity
    if model is not None:  # the option wins over the config's [stiffness] model
        options["model"] = model
    ms = mesh_stiffness(pair, faults=faults, **options)
    healthy = (mesh_stiffness(pair, **{**options, "revolutions": ms.revolutions})
               if faults else None)  # over the same record length

    output_folder(out)
    ms.to_pandas().to_csv(csv_path)
    written = [csv_path]
    if plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from geardyn.plots.stiffness import plot_mesh_stiffness

        fig = plot_mesh_stiffness(ms, healthy)
        fig.savefig(png_path, dpi=120)
        plt.close(fig)
        written.append(png_path)
    _summary(console, ms, healthy, iso6336.method_b(pair))
    for path in written:
        console.print(f"wrote {path}")
