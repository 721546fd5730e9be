"""rotorsid for Python: aero-elastic stability of wind-turbine rotors by
system identification.

The functions mirror the ``rotorsid`` command line. Keyword arguments are
the command's flags (``rotor_speed=9.0`` is ``--rotor-speed 9.0``; ``True``
is a bare flag; a list is comma separated; ``None`` leaves the CLI default),
parsed by the CLI's own definitions and computed by the CLI's own code, so
the returned dicts have exactly the schema of ``rotorsid <command> --json``
and the same numbers, bit for bit. Time series are numpy arrays.

Errors raise ``ValueError`` (bad input, numerical failure) or ``OSError``
(a file that cannot be read) with the CLI's message. The GIL is released
while the computation runs.

    >>> import rotorsid
    >>> lin = rotorsid.linearize(blade="nrel5mw", wind=8.0, rotor_speed=9.0, pitch=0.0)
    >>> [round(m["frequency_hz"], 3) for m in lin["modes"][:2]]  # doctest: +SKIP
"""

from __future__ import annotations

import json
import os
import math
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import _rotorsid

__all__ = ["identify", "linearize", "bem", "floquet", "simulate", "analyze", "read_record", "to_dataframe", "__version__"]

__version__: str = _rotorsid.__version__

#: The CLI's default relative tolerance of a record's time step.
TIME_TOLERANCE = 1e-3


def _flag_value(value: Any) -> str:
    """One option value as the CLI would be given it on the command line."""
    if isinstance(value, bool):
        raise TypeError("a bool is a bare flag, not a value")
    if isinstance(value, float):
        # repr is the shortest text that reads back as the same float, so the
        # CLI's parser sees exactly this number
        return repr(value)
    if isinstance(value, (int, str)):
        return str(value)
    if isinstance(value, (np.floating, np.integer)):
        return _flag_value(value.item())
    if isinstance(value, (list, tuple)):
        return ",".join(_flag_value(v) for v in value)
    raise TypeError(f"option value {value!r} of type {type(value).__name__}")


def _options(options: Mapping[str, Any]) -> List[str]:
    """Keyword arguments as CLI flags: ``rotor_speed=9.0`` -> ``--rotor-speed=9.0``."""
    argv: List[str] = []
    for key, value in options.items():
        if value is None or value is False:
            continue
        flag = "--" + key.replace("_", "-")
        if value is True:
            argv.append(flag)
        elif isinstance(value, Mapping):
            # a repeated NAME=VALUE flag: groups={"flap": ["q1", "q2"]} ->
            # --groups=flap=q1,q2; param={"gamma": 6.0} -> --param=gamma=6.0
            for name, item in value.items():
                argv.append(f"{flag}={name}={_flag_value(item)}")
        else:
            argv.append(f"{flag}={_flag_value(value)}")
    return argv


def _load(text: str) -> Dict[str, Any]:
    return json.loads(text)


# --- records -----------------------------------------------------------------


def read_record(path: Union[str, os.PathLike], time_tolerance: float = TIME_TOLERANCE) -> Dict[str, Any]:
    """Read a record file in any format ``rotorsid identify`` reads.

    rotorsid capture CSV (with its JSON sidecar), delimited text with a time
    column, OpenFAST ``.out`` / ``.outb``, HAWC2 ``.sel`` + ``.dat``.

    Returns a dict: ``channels`` (names), ``units`` (``None`` where the file
    gives none), ``dt`` [s], ``t0`` [s], ``samples`` (an ``n_samples x
    n_channels`` float64 array that owns the buffer read by Rust: no copy),
    ``data`` (name -> column of ``samples``, views, not copies), ``time``
    [s] (``t0 + k dt``), ``metadata`` (the sidecar's metadata) and ``source``.
    The dict can be given to :func:`identify` as it is.
    """
    return _record_dict(*_rotorsid.read_record(str(path), float(time_tolerance)))


def _record_dict(names, units, dt, t0, samples, metadata, source) -> Dict[str, Any]:
    """The record dict of :func:`read_record` and :func:`simulate`."""
    return {
        "channels": names,
        "units": units,
        "dt": dt,
        "t0": t0,
        "samples": samples,
        "data": {name: samples[:, j] for j, name in enumerate(names)},
        "time": t0 + dt * np.arange(samples.shape[0], dtype=np.float64),
        "metadata": json.loads(metadata),
        "source": source,
    }


def to_dataframe(record: Mapping[str, Any]):
    """A record from :func:`read_record` as a pandas DataFrame indexed by time
    [s] (needs pandas; the columns are the record's channels)."""
    import pandas as pd  # optional dependency

    return pd.DataFrame(
        record["samples"],
        columns=list(record["channels"]),
        index=pd.Index(record["time"], name="time"),
        copy=False,
    )


def _is_read_record(data: Any) -> bool:
    return (
        isinstance(data, Mapping)
        and "samples" in data
        and "channels" in data
        and "dt" in data
        and getattr(data["samples"], "ndim", 0) == 2
    )


def _dt_from_time(time: Any, time_tolerance: float) -> tuple:
    """dt and t0 from a time column, as the CLI's CSV reader takes them:
    dt = (t_last - t_0) / (n - 1), every sample within the tolerance of the grid."""
    t = np.asarray(time, dtype=np.float64)
    if t.ndim != 1 or t.size < 2:
        raise ValueError("`time` must be a 1-D array of at least 2 samples")
    if not np.all(np.isfinite(t)):
        raise ValueError("`time` holds a value that is not finite")
    n = t.size
    dt = float((t[n - 1] - t[0]) / (n - 1))
    if not dt > 0.0:
        raise ValueError(f"`time` does not increase (dt = {dt})")
    off = np.abs(t - (t[0] + np.arange(n) * dt))
    k = int(np.argmax(off))
    if off[k] > time_tolerance * dt:
        raise ValueError(
            f"`time` sample {k} is {float(t[k])} s, off the uniform grid t0 + k dt = "
            f"{float(t[0] + k * dt)} s by more than {time_tolerance} dt"
        )
    return dt, float(t[0])


def _record_in(data: Any, dt: Optional[float], time_tolerance: float) -> tuple:
    """(names, units, dt, t0, columns) for the native identify."""
    if _is_read_record(data):
        samples = np.asarray(data["samples"], dtype=np.float64)
        names = list(data["channels"])
        units = list(data.get("units") or [None] * len(names))
        columns = [samples[:, j] for j in range(samples.shape[1])]
        return names, units, float(data["dt"]), float(data.get("t0", 0.0)), columns
    if hasattr(data, "columns") and hasattr(data, "__getitem__") and not isinstance(data, Mapping):
        # a pandas DataFrame: its columns, by name
        data = {str(c): data[c].to_numpy() for c in data.columns}
    if not isinstance(data, Mapping):
        raise ValueError(
            f"a record must be a dict of name -> 1-D array, a DataFrame or a read_record() dict, "
            f"not {type(data).__name__}"
        )
    names: List[str] = []
    columns = []
    time = None
    for name, values in data.items():
        a = np.asarray(values, dtype=np.float64)
        if a.ndim != 1:
            raise ValueError(f"channel `{name}` must be a 1-D array, not of shape {a.shape}")
        if name == "time":
            time = a
            continue
        names.append(str(name))
        columns.append(a)
    t0 = 0.0
    if time is not None:
        t_dt, t0 = _dt_from_time(time, time_tolerance)
        if dt is None:
            dt = t_dt
        elif not abs(dt - t_dt) <= time_tolerance * dt:
            raise ValueError(f"dt = {dt} s does not match the `time` column's step {t_dt} s")
    if dt is None:
        raise ValueError("dt [s] is required when the record has no `time` column")
    dt = float(dt)
    if not (math.isfinite(dt) and dt > 0.0):
        raise ValueError(f"dt = {dt} must be finite and > 0")
    return names, [None] * len(names), dt, t0, columns


RecordLike = Union[Mapping[str, Any], Any]


def identify(
    data: Union[RecordLike, Sequence[RecordLike]],
    dt: Optional[float] = None,
    states: Optional[Sequence[str]] = None,
    method: str = "state",
    channels: Optional[Sequence[str]] = None,
    *,
    time_tolerance: float = TIME_TOLERANCE,
    **options: Any,
) -> Dict[str, Any]:
    """Identify a linear model from records: ``rotorsid identify``.

    ``data`` is one record or a list of records (one experiment each; pairs
    never span two records). A record is a dict of channel name -> 1-D array
    (a ``time`` entry, if any, gives dt and t0), a pandas DataFrame, or a dict
    from :func:`read_record`. ``dt`` [s] is the sample interval when no
    ``time`` is given.

    ``method``: ``"state"`` (least squares on the full state; ``states``
    selects them), ``"era"`` or ``"ssi-cov"`` (output-only; ``channels``
    selects them). Further options are the CLI's flags: ``outputs``,
    ``groups`` (a dict name -> channels, or a list of ``"name=a,b"``),
    ``displacements``, ``remove_mean``, ``max_condition``, ``rank``,
    ``bootstrap``, ``seed``, ``references``, ``order``, ``max_order``,
    ``block_rows``, ...

    Returns the dict of ``rotorsid identify --json``.
    """
    records = list(data) if isinstance(data, (list, tuple)) else [data]
    if not records:
        raise ValueError("no records")
    inputs = [_record_in(r, dt, time_tolerance) for r in records]
    if isinstance(options.get("groups"), (list, tuple)):
        groups = options.pop("groups")
        argv_groups = [f"--groups={g}" for g in groups]
    else:
        argv_groups = []
    argv = _options(
        {"method": method if method != "state" else None, "states": states, "channels": channels, **options}
    ) + argv_groups
    return _load(_rotorsid.identify_json(argv, inputs))


# --- models --------------------------------------------------------------------


def linearize(
    blade: Optional[str] = None,
    wind: Optional[float] = None,
    rotor_speed: Optional[float] = None,
    pitch: Optional[float] = None,
    wake: Optional[str] = None,
    induction: Optional[str] = None,
    *,
    model: Optional[str] = None,
    **options: Any,
) -> Dict[str, Any]:
    """Steady state and exact modes: ``rotorsid linearize``.

    ``blade``: ``"nm80"``, ``"nrel5mw"`` or a blade TOML file; ``wind`` [m/s]
    (rotor speed and pitch from the blade's schedule unless given:
    ``rotor_speed`` [rpm], ``pitch`` [deg]); ``wake``: ``"frozen"`` or
    ``"dynamic"``; ``induction``: ``"uniform"`` or ``"annular"``;
    ``aero="off"`` for the structure alone. Or ``model``: a multibody model
    file (TOML), with ``time`` [s] and ``tolerance`` [N m].

    Returns the dict of ``rotorsid linearize --json``.
    """
    argv = _options(
        {
            "blade": blade,
            "wind": wind,
            "rotor_speed": rotor_speed,
            "pitch": pitch,
            "wake": wake,
            "induction": induction,
            "model": None if model is None else str(model),
            **options,
        }
    )
    return _load(_rotorsid.linearize_json(argv))


def bem(
    blade: str,
    wind: float,
    rpm: float,
    pitch: float,
    induction: Optional[str] = None,
    *,
    no_losses: bool = False,
    drag_in_induction: Optional[str] = None,
) -> Dict[str, Any]:
    """Steady BEM of a rigid rotor: ``rotorsid bem``.

    ``blade``: ``"nrel5mw"``, ``"nm80"`` or a rotor TOML file; ``wind`` [m/s],
    ``rpm`` [rpm], ``pitch`` [deg, positive towards feather]; ``induction``:
    ``"annular"`` (the CLI default) or ``"uniform"``; ``no_losses`` switches
    the Prandtl tip and hub losses off; ``drag_in_induction``: ``"on"`` (the
    CLI default) or ``"off"`` (lift alone in the momentum balance, AeroDyn's
    default).

    Returns the dict of ``rotorsid bem --json`` (power, thrust, C_P, C_T and
    the sections).
    """
    argv = _options(
        {
            "blade": str(blade),
            "wind": float(wind),
            "rpm": float(rpm),
            "pitch": float(pitch),
            "induction": induction,
            "no_losses": no_losses,
            "drag_in_induction": drag_in_induction,
        }
    )
    return _load(_rotorsid.bem_json(argv))


def floquet(
    case: Optional[str] = None,
    blade: Optional[str] = None,
    wind: Optional[float] = None,
    **options: Any,
) -> Dict[str, Any]:
    """Floquet stability of a periodic rotor, identified and exact:
    ``rotorsid floquet``.

    ``case="flaplag"`` (the reference flap-lag rotor; ``param={"gamma": 6.0}``
    overrides its parameters) or ``blade`` (``"nm80"``, ``"nrel5mw"`` or a
    blade file, made rigid) at ``wind`` [m/s]. Further flags: ``yaw`` [deg],
    ``yaw_rate`` [deg/s], ``shear``, ``hub_height`` [m], ``crossflow``
    (``[vy, vz]`` [m/s]), ``gravity`` (``"on"``/``"off"``), ``per_rev_squared``
    (``[K, K2]``), ``samples_per_rev``, ``steps_per_sample``, ``revolutions``,
    ``perturbation``.

    Returns the dict of ``rotorsid floquet --json``.
    """
    argv = _options({"case": case, "blade": blade, "wind": wind, **options})
    return _load(_rotorsid.floquet_json(argv))


def simulate(
    blade: str,
    wind: float,
    duration: Optional[float] = None,
    *,
    dt: Optional[float] = None,
    sample_rate: Optional[float] = None,
    **options: Any,
) -> Dict[str, Any]:
    """Steady state and free decay of a blade: ``rotorsid simulate --blade``.

    ``blade`` (``"nm80"``, ``"nrel5mw"`` or a blade file) at ``wind`` [m/s]
    on its schedule, perturbed by the reference perturbation
    (``amplitude_scale``), integrated by RK4 for ``duration`` [s] at step
    ``dt`` [s] and sampled at ``sample_rate`` [Hz] (CLI defaults: 40 s,
    0.5 ms, 2 kHz); ``wake``, ``induction`` as in :func:`linearize`.

    Returns the record the CLI writes as CSV (steady state subtracted), as
    the dict of :func:`read_record`, its samples owned by numpy without a
    copy; give it to :func:`identify` as it is.
    """
    argv = _options(
        {"blade": blade, "wind": wind, "duration": duration, "dt": dt, "sample_rate": sample_rate, **options}
    )
    return _record_dict(*_rotorsid.simulate(argv))


def analyze(
    blade: Optional[str] = None,
    winds: Optional[Sequence[float]] = None,
    wake: Optional[str] = None,
    induction: Optional[str] = None,
    *,
    duration: Optional[float] = None,
    threads: Optional[int] = None,
    **options: Any,
) -> Dict[str, Any]:
    """The reference study: ``rotorsid analyze`` (CLI defaults: ``nm80`` at
    7, 10, 13, 16, 19 m/s, dynamic wake, uniform induction, 40 s decays).

    Per wind speed [m/s] the steady state, the exact linearization, the free
    decays of the ``excitation`` (``"modes"`` or ``"reference"``), their
    identification, the verdict on every mode and the pairing with the exact
    modes; modes tracked across wind speeds. ``threads``: worker threads
    (default: the available cores; the result is the same for any number).
    ``strict=True`` raises ``ValueError`` when a mode of interest (the first
    ``modes`` tracks) is not ``good``. No file is written: records and
    figures are the CLI's (``rotorsid analyze --out DIR``).

    Returns the dict of the CLI's ``summary.json``.
    """
    argv = _options(
        {
            "blade": blade,
            "winds": None if winds is None else [float(w) for w in winds],
            "wake": wake,
            "induction": induction,
            "duration": duration,
            "threads": threads,
            **options,
        }
    )
    return _load(_rotorsid.analyze_json(argv))
