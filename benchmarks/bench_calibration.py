"""Cost of one calibration evaluation on the gear0 rig (23/46, 2000 rpm, 25.6 kHz, two runouts).

A calibration changes the gear errors at almost every run, so the extended-contact table is
rebuilt per run. Baseline in the same process: building the per-pair table from the record
each time (``pair_table._pair_table``, what every run paid before the record's per-pair table
was cached and only the errors were written into its gap columns); ours: ``pair_table``.
The whole evaluation (simulate 2 revolutions after the default settle, read 8 lines) is timed
too, as the unit of ``geardyn calibrate``'s cost.
"""

import dataclasses
import timeit
import warnings

import numpy as np

import geardyn
from geardyn.calibration import Rig, simulated_features
from geardyn.config import load_simulation_config
from geardyn.dynamics import pair_table as PT
from geardyn.dynamics.simulate import mesh_table

FS = 25600.0


def best_ms(fn, number=5):
    return 1e3 * min(timeit.repeat(fn, number=number, repeat=5)) / number


def main():
    from pathlib import Path

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", geardyn.GearDesignWarning)
        rig_file = Path(__file__).resolve().parents[1] / "examples" / "gear0_rig.toml"
        config = load_simulation_config(rig_file)
        system = config.build().system
        record = geardyn.mesh_stiffness(system.pair)
    table, _ = mesh_table(record, system.pair)
    table = np.ascontiguousarray(np.tile(table, (1, 2)).T)
    errors = [dataclasses.replace(system.errors, pinion_runout=1e-6 * (1 + i % 7))
              for i in range(40)]
    count = iter(range(10**9))

    def ours():
        PT.pair_table(record, system.pair, table, errors=errors[next(count) % 40], repeat=2)

    def baseline():
        PT._pair_table(record, system.pair, table, PT.DEFAULT_GAP_LIMIT, True, 2)

    ours()
    t_ours, t_base = best_ms(ours), best_ms(baseline)
    rig = Rig(system)
    simulated_features(rig, FS)  # the scenario's stiffness record, cached from here on
    t_eval = best_ms(lambda: simulated_features(
        Rig(dataclasses.replace(system, errors=errors[next(count) % 40])), FS))
    print(f"extended-contact table with new errors: {t_ours:.2f} ms vs rebuilt {t_base:.2f} ms"
          f" ({t_base / t_ours:.1f}x)")
    print(f"one calibration evaluation (simulate + 8 lines): {t_eval:.1f} ms")


if __name__ == "__main__":
    main()
