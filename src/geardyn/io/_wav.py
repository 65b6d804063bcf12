"""WAV files (PCM 8/16/24/32-bit or float), as a recorder or a sound card writes them."""

from __future__ import annotations

import struct
import warnings
from pathlib import Path

import numpy as np

from geardyn._errors import GearDesignError
from geardyn.io import _rate
from geardyn.io._record import Recording

# Integer PCM -> fraction of full scale: the file stores no calibration, so the honest unit is
# "FS" (1 = full scale of the converter), to be multiplied by the recorder's sensitivity.
_FULL_SCALE = {"int16": 32768.0, "int32": 2147483648.0, "uint8": 128.0}


def read_wav(path: Path, *, fs: float | None, channels) -> Recording:
    from scipy.io import wavfile

    source = path.name
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            rate, samples = wavfile.read(path, mmap=False)
    except (ValueError, EOFError, OSError, struct.error) as exc:
        raise GearDesignError(
            f"{source} is not a readable WAV file ({exc}): check that it is complete"
        ) from None
    notes = [f"WAV: {w.message}" for w in caught]
    samples = np.asarray(samples)
    if samples.ndim == 1:
        samples = samples[:, None]
    kind = samples.dtype.name
    if kind in _FULL_SCALE:
        offset = 128.0 if kind == "uint8" else 0.0
        samples = (samples.astype(np.float64) - offset) / _FULL_SCALE[kind]
        unit = "FS"
    else:
        unit = ""
    data = {f"ch{j}": samples[:, j] for j in range(samples.shape[1])}
    probe = Recording(path, "WAV", float("nan"), "", data, {})
    chosen = probe.select(channels)
    fs_value, fs_source = _rate.resolve(fs, float(rate), "WAV header rate", source)
    return Recording(path, f"WAV ({kind})", fs_value, fs_source, {n: data[n] for n in chosen},
                     {n: unit for n in chosen}, {"wav_dtype": kind}, 0.0, None, tuple(notes))
