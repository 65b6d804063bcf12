"""Write tests/data/pipeline_golden.npz: the signals of the four seed cases and of a small
dataset, as the pipeline computed them BEFORE it became one ``geardyn.Scenario`` (commit
4f4d695 on main; kept as pipeline_golden_rk4.npz, the integrator of then). Rewritten with this
script when the default integrator became "events" (issue 15), after checking that the RK4 path
still reproduced the old file, when its kernel began to use fused multiply-adds (round-off,
see test_golden.py), and when the default record became the periodic steady state (the file
before is pipeline_golden_integrated.npz, see test_golden.py). The golden tests (test_golden.py)
compare today's pipeline with these.

    .venv/bin/python tests/pipeline/make_golden.py

Cases: the four seed cases (``geardyn.study.run_case`` of ``seed_config``), 0.1 s each, plus the
crack with 20 dB of noise (seed 3); a dataset of a healthy, a pinion-crack and a pinion-missing
case at two torques and two noise levels (gear-tooth faults are left out: their old records
were wrong, the bug issue 11 fixes).
"""

import math
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
OUT = HERE.parent / "data" / "pipeline_golden.npz"
DURATION = 0.2
STRIDE = 8  # every 8th sample is stored (size); the full-record sums are stored as well


def thin(values) -> dict:
    """Every STRIDE-th sample, and the sum and sum of squares of the whole record."""
    x = np.asarray(values, dtype=float)
    return {"": x[..., ::STRIDE], "_sum": x.sum(axis=-1), "_sumsq": (x * x).sum(axis=-1)}

DATASET = {
    "dataset": {"seed": 11, "duration": DURATION, "samples_per_combination": 1,
                "signals": ["acceleration", "mesh_force", "transmission_error"],
                "indicators": ["rms", "kurtosis", "fm4"]},
    "axes": {"pinion_torque": [15.0, 25.0], "snr_db": [20.0, math.inf]},
    "cases": [{"label": "healthy"},
              {"label": "crack", "faults": [{"type": "crack", "depth": 1.0e-3}]},
              {"label": "missing", "faults": [{"type": "missing", "tooth": 3}]}],
}

STUDY_CASES = {  # golden name -> (seed case, snr_db, seed)
    "healthy": ("healthy", None, 0),
    "crack": ("crack", None, 0),
    "pit": ("pit", None, 0),
    "missing": ("missing", None, 0),
    "crack_noisy": ("crack", 20.0, 3),
}


def study_arrays() -> dict:
    from geardyn.case import run_case
    from geardyn.study import seed_config

    out = {}
    for key, (name, snr_db, seed) in STUDY_CASES.items():
        case = run_case(name, seed_config(name, duration=DURATION, snr_db=snr_db, seed=seed))
        records = {"signal": case.signal, "tvms": case.stiffness.total,
                   **{comp: values for comp, (values, _) in case.companions.items()}}
        for comp, values in records.items():
            out.update({f"study/{key}/{comp}{k}": v for k, v in thin(values).items()})
        summary = case.analysis.summary()
        names = sorted(summary)
        out[f"study/{key}/summary_names"] = np.array(names)
        out[f"study/{key}/summary"] = np.array([summary[n] for n in names], dtype=float)
    return out


def dataset_arrays() -> dict:
    import xarray as xr

    from geardyn.datasets import make_dataset, parse_spec

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "golden.zarr"
        make_dataset(parse_spec(DATASET), path, workers=1, progress=False)
        ds = xr.open_zarr(path).load()
    out = {}
    for name in DATASET["dataset"]["signals"]:
        out.update({f"dataset/{name}{k}": v for k, v in thin(ds[name].values).items()})
    for name in DATASET["dataset"]["indicators"]:
        out[f"dataset/{name}"] = np.asarray(ds[name].values, dtype=float)
    out["dataset/pinion_torque"] = np.asarray(ds["pinion_torque"].values, dtype=float)
    out["dataset/snr_db"] = np.asarray(ds["snr_db"].values, dtype=float)
    return out


if __name__ == "__main__":
    import warnings

    warnings.simplefilter("ignore")
    arrays = {**study_arrays(), **dataset_arrays()}
    np.savez_compressed(OUT, **arrays)
    print(f"wrote {OUT} ({OUT.stat().st_size / 1e3:.0f} kB, {len(arrays)} arrays)", file=sys.stderr)
