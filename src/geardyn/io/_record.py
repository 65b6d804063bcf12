"""What a reader returns: a :class:`Recording` (all channels of one file) and, per channel, a
:class:`SignalRecord` (one uniformly sampled signal with what is known about it)."""

from __future__ import annotations

import re
import warnings
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from geardyn._errors import GearDesignError, GearDesignWarning
from geardyn._validate import require_finite_array, suggest


@dataclass(frozen=True)
class SignalRecord:
    """A uniformly sampled signal with what is known about it.

    Attributes
    ----------
    values : ndarray, shape (n,)
        The signal.
    fs : float
        Sampling rate [Hz].
    name, units : str
        Name and unit of the signal (``"acceleration"``, ``"m/s^2"``); units ``""`` if unknown.
    attrs : dict
        Metadata read from the file (``case``, ``shaft_frequency_hz``, ``pinion_teeth``,
        ``time_start``; for a measured file also ``source``, ``fs_source``, ``channel_index``).
    companions : dict
        Other series of the same length in the file, by name.

    Examples
    --------
    >>> import numpy as np
    >>> from geardyn.io import SignalRecord
    >>> rec = SignalRecord(np.zeros(512), 25600.0, "acc", "m/s^2", {"time_start": 0.5})
    >>> rec.duration, float(rec.time[1])
    (0.02, 0.5000390625)
    """

    values: np.ndarray
    fs: float
    name: str = "signal"
    units: str = ""
    attrs: Mapping[str, Any] = field(default_factory=dict)
    companions: Mapping[str, np.ndarray] = field(default_factory=dict)

    @property
    def time(self) -> np.ndarray:
        """Sample times [s] (from 0, or from the file's first time stamp)."""
        start = float(self.attrs.get("time_start", 0.0))
        return start + np.arange(self.values.size) / self.fs

    @property
    def duration(self) -> float:
        """Length of the record [s]."""
        return self.values.size / self.fs


@dataclass(frozen=True, eq=False)
class Recording:
    """Every channel of one file, read once, with the sampling rate and where it came from.

    Attributes
    ----------
    source : Path
        The file read.
    format : str
        What it was read as (``"MATLAB v5"``, ``"MATLAB v7.3 (HDF5)"``, ``"WAV"``, ``"NetCDF-3"``,
        ``"CSV"``, ``"TSV"``...; ``" (gzip)"`` appended when compressed).
    fs : float
        Sampling rate [Hz], common to every channel.
    fs_source : str
        Where ``fs`` came from (``"header Head_1.SampFreq"``, ``"time column 'Time (s)'"``,
        ``"fs attribute"``, ``"given (fs=)"``...).
    data : Mapping[str, ndarray]
        The channels by name, in file order, as stored (float32 stays float32).
    units : Mapping[str, str]
        Unit of each channel, ``""`` where the file does not state one.
    attrs : Mapping[str, Any]
        File-level metadata (header fields, NetCDF attributes, scalars).
    time_start : float
        Time of the first sample [s] (first time stamp, or 0).
    main : str or None
        The channel the file names as its signal (NetCDF ``signal`` attribute), if any.
    notes : tuple of str
        What the reader decided for the user (a duplicated variable resolved, a time column
        recognised...): shown by ``geardyn analyze``.

    Examples
    --------
    >>> import numpy as np, tempfile, pathlib
    >>> from geardyn.io import read_recording
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "rig.csv"
    >>> t = np.arange(1000) / 51200.0
    >>> np.savetxt(path, np.column_stack([t, np.sin(4e3 * t), np.cos(4e3 * t)]), fmt="%.8f",
    ...            delimiter=",", header="Time (s),acc x,acc y", comments="")
    >>> rec = read_recording(path)
    >>> rec.names, rec.fs, rec.fs_source
    (('acc x', 'acc y'), 51200.0, "time column 'Time (s)'")
    >>> rec.listing()
    "0 'acc x', 1 'acc y'"
    >>> rec.channel(1).name
    'acc y'
    """

    source: Path
    format: str
    fs: float
    fs_source: str
    data: Mapping[str, np.ndarray]
    units: Mapping[str, str]
    attrs: Mapping[str, Any] = field(default_factory=dict)
    time_start: float = 0.0
    main: str | None = None
    notes: tuple[str, ...] = ()

    @property
    def names(self) -> tuple[str, ...]:
        """Channel names, in file order (index i is ``names[i]``)."""
        return tuple(self.data)

    def __len__(self) -> int:
        return len(self.data)

    def __iter__(self):
        return iter(self.data)

    def __contains__(self, name: object) -> bool:
        return name in self.data

    def listing(self) -> str:
        """The channels as messages list them.

        Returns
        -------
        str
            ``0 'Data1', 1 'Data2'``: index and name of each channel.
        """
        return ", ".join(f"{i} {n!r}" for i, n in enumerate(self.data))

    def resolve(self, key: str | int | None = None) -> str:
        """The channel name for a key; raises listing the channels when it is ambiguous.

        Parameters
        ----------
        key : str, int or None
            A name (exact, else ignoring case, spaces and underscores), an index (int or
            digits; negative from the end), or None for the only channel (or the file's main
            one).

        Returns
        -------
        str
            The channel's name.
        """
        names = self.names
        where = self.source.name
        if key is None:
            if len(names) == 1:
                return names[0]
            if self.main is not None and self.main in self.data:
                return self.main
            raise GearDesignError(
                f"{where} has {len(names)} channels: {self.listing()}; choose one with "
                "channel= (--channel NAME|INDEX, or --channel all)"
            )
        if isinstance(key, (int, np.integer)) and not isinstance(key, bool):
            index = int(key)
        elif isinstance(key, str) and key in self.data:
            return key
        elif isinstance(key, str) and re.fullmatch(r"-?\d+", key.strip()):
            index = int(key)
        elif isinstance(key, str):
            folded = [n for n in names if _fold(n) == _fold(key)]
            if len(folded) == 1:
                return folded[0]
            raise GearDesignError(
                f"{where}: channel must be one of {self.listing()}; got {key!r}"
                f"{suggest(key, names)}"
            )
        else:
            raise GearDesignError(
                f"{where}: channel must be a name or an index; got {key!r} ({self.listing()})"
            )
        if not -len(names) <= index < len(names):
            raise GearDesignError(
                f"{where}: channel index must be in [0, {len(names) - 1}]; got {index} "
                f"(channels: {self.listing()})"
            )
        return names[index]

    def select(self, keys: str | int | Iterable[str | int] | None = None) -> tuple[str, ...]:
        """Channel names for several keys, in the order given, without repeats.

        Parameters
        ----------
        keys : str, int, iterable of them, or None
            Keys as :meth:`resolve` takes them; ``"all"`` or None: every channel.

        Returns
        -------
        tuple of str
        """
        if keys is None or (isinstance(keys, str) and keys.lower() == "all"):
            return self.names
        if isinstance(keys, (str, int, np.integer)):
            keys = [keys]
        chosen: list[str] = []
        for key in keys:
            if isinstance(key, str) and key.lower() == "all":
                return self.names
            name = self.resolve(key)
            if name not in chosen:
                chosen.append(name)
        return tuple(chosen)

    def channel(self, key: str | int | None = None) -> SignalRecord:
        """One channel as a :class:`SignalRecord`, float64 and checked finite.

        Parameters
        ----------
        key : str, int or None
            As :meth:`resolve` takes it.

        Returns
        -------
        SignalRecord
            Its ``companions`` are the other channels of the same length (e.g. a tacho), its
            ``attrs`` the file's with ``source``, ``fs_source``, ``time_start``,
            ``channel_index`` and ``format``. A channel that increases at every sample (a time
            column not named as one) is returned with a :class:`geardyn.GearDesignWarning`.
        """
        name = self.resolve(key)
        raw = self.data[name]
        values = require_finite_array(
            f"{self.source.name} channel {name!r}", np.asarray(raw, dtype=float)
        )
        if values.size >= 16 and np.all(np.diff(values) > 0):
            warnings.warn(
                f"{self.source.name}: channel {name!r} increases at every sample, like a time "
                "column: name it 'time' (or 'Time (s)') so that it gives the rate instead",
                GearDesignWarning, stacklevel=2,
            )
        attrs = dict(self.attrs)
        attrs.update(source=str(self.source), fs_source=self.fs_source,
                     time_start=self.time_start, channel_index=self.names.index(name),
                     format=self.format)
        companions = {n: np.asarray(v) for n, v in self.data.items()
                      if n != name and np.shape(v) == raw.shape}
        return SignalRecord(values, self.fs, name, self.units.get(name, ""), attrs, companions)


def _fold(name: str) -> str:
    return re.sub(r"[\s_]+", "", name).casefold()


def safe_stem(text: str) -> str:
    """A channel name made safe as part of a file name.

    Parameters
    ----------
    text : str
        A channel name such as ``Data[0]`` or ``channels/acc 1``.

    Returns
    -------
    str
        Letters, digits, ``.``, ``_`` and ``-`` only (``"channel"`` if nothing is left).

    Examples
    --------
    >>> from geardyn.io import safe_stem
    >>> safe_stem("channels/acc 1"), safe_stem("Data[0]")
    ('channels_acc_1', 'Data_0')
    """
    cleaned = re.sub(r"[^A-Za-z0-9._-]+", "_", text).strip("._")
    return cleaned or "channel"
