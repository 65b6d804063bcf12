"""`geardyn compare MEASURED SIMULATED`: a measured and a simulated signal side by side."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from geardyn._errors import GearDesignError
from geardyn.cli._app import QUIET_OPTION, app, make_console


def _simulated(path: Path, fs: float | None, channel: str | None, duration: float | None):
    """(signal, fs, pinion shaft Hz or None, (z_p, z_g) or None) of a signal file or a config."""
    if path.suffix.lower() == ".toml":
        from geardyn.calibration.settings import strip_calibration
        from geardyn.config import parse_simulation_config, read_toml

        config = parse_simulation_config(strip_calibration(read_toml(path)), source=path.name)
        scenario = config.scenario()  # with its [chain], if any
        if duration is not None:
            scenario = scenario.replace(duration=duration)
        result = scenario.run()
        pair = scenario.system.pair
        return (result.signal, scenario.fs, scenario.system.pinion_rotation_hz,
                (pair.pinion.teeth, pair.gear.teeth))
    from geardyn.cli.calibrate import read_measured

    signal, rate, _ = read_measured(path, channel, fs)
    return signal, rate, None, None


@app.command()
def compare(
    measured: Annotated[Path, typer.Argument(help="Measured signal file.", metavar="MEASURED")],
    simulated: Annotated[Path, typer.Argument(help="Simulated signal file (geardyn .nc, CSV...)"
                                              " or a rig config .toml to simulate.",
                                              metavar="SIMULATED")],
    teeth: int | None = typer.Option(None, "--teeth", min=1, help="Pinion teeth (default: "
                                     "from a config)."),
    gear_teeth: int | None = typer.Option(None, "--gear-teeth", min=1,
                                          help="Gear teeth (default: from a config)."),
    # no typer min= on the numbers: NaN passes it with a wrong message; checked below
    rpm: float | None = typer.Option(None, "--rpm", help="Nominal pinion speed "
                                     "[rpm] near which the mesh lines are sought (default: "
                                     "the simulated speed)."),
    fs: float | None = typer.Option(None, "--fs",
                                    help="Sampling rate of MEASURED if its file lacks it [Hz]."),
    channel: str | None = typer.Option(None, "--channel",
                                       help="Variable or column of MEASURED."),
    duration: float | None = typer.Option(None, "--duration",
                                          help="Simulated duration for a config [s]."),
    out: Annotated[Path, typer.Option("--out", "-o", help="Folder to write into.")
                   ] = Path("."),
    quiet: bool = QUIET_OPTION,
) -> None:
    """Spectra, order spectra, TSA and indicators of MEASURED and SIMULATED in one figure and
    one table, both through the same analysis (levels re each one's largest mesh harmonic).

    Writes OUT/<measured>_vs_<simulated>.png and .csv.

    Examples:

        geardyn compare ../shared/data/measured/gear0/Chan12.mat examples/gear0_rig_fitted.toml

        geardyn compare rig.csv runs/healthy.nc --fs 25600 --teeth 23 --gear-teeth 46 --rpm 2000
    """
    from geardyn._validate import require_in_range
    from geardyn.cli._paths import output_folder
    from geardyn.cli.calibrate import read_measured
    from geardyn.measurement.compare import compare as run_compare

    console = make_console(quiet)
    # every option checked before the (possibly long) simulation of a config
    for option, value, high in (("--rpm", rpm, 1e6), ("--fs", fs, 1e8),
                                ("--duration", duration, 3600.0)):
        if value is not None:
            require_in_range(option, value, 0.0, high, low_open=True)
    output_folder(out, create=False)
    x_m, fs_m, _ = read_measured(measured, channel, fs)
    x_s, fs_s, shaft_s, teeth_s = _simulated(simulated, None, None, duration)
    z = (teeth if teeth is not None else (teeth_s or (None, None))[0],
         gear_teeth if gear_teeth is not None else (teeth_s or (None, None))[1])
    if z[0] is None or z[1] is None:
        raise GearDesignError("--teeth and --gear-teeth are required unless SIMULATED is a "
                              "config; got " + f"teeth={z[0]!r}, gear_teeth={z[1]!r}")
    nominal = rpm / 60.0 if rpm is not None else shaft_s
    if nominal is None:
        raise GearDesignError("--rpm is required unless SIMULATED is a config (the speed near "
                              "which the mesh lines are sought)")
    result = run_compare(x_m, x_s, fs_m, fs_s, teeth=(int(z[0]), int(z[1])),
                         nominal_shaft_hz=nominal,
                         simulated_shaft_hz=shaft_s,
                         labels=(f"measured {measured.name}", f"simulated {simulated.name}"))
    output_folder(out)
    stem = f"{measured.stem}_vs_{simulated.stem}"
    table = result.table()
    table.to_csv(out / f"{stem}.csv")
    result.figure(title=f"{measured.name} (measured) vs {simulated.name} (simulated)").savefig(
        out / f"{stem}.png", dpi=120)
    console.print(table.round(3).to_string(), markup=False)
    console.print(f"Wrote {out / (stem + '.png')}, {out / (stem + '.csv')}.", markup=False)
