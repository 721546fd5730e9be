"""Type stubs of the native module ``rotorsid._rotorsid`` (PyO3).

Each ``*_json`` function takes a command's options as CLI flags
(``["--wind=8.0"]``) and returns the JSON text of ``rotorsid <command> --json``.
"""

from typing import List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str

RecordIn = Tuple[
    Sequence[str],
    Sequence[Optional[str]],
    float,
    float,
    Sequence[npt.NDArray[np.float64]],
]

def identify_json(options: Sequence[str], records: Sequence[RecordIn]) -> str:
    """``rotorsid identify OPTIONS`` on records (names, units, dt [s], t0 [s], columns)."""

def linearize_json(options: Sequence[str]) -> str:
    """``rotorsid linearize OPTIONS``."""

def bem_json(options: Sequence[str]) -> str:
    """``rotorsid bem OPTIONS``."""

def floquet_json(options: Sequence[str]) -> str:
    """``rotorsid floquet OPTIONS``."""

def analyze_json(options: Sequence[str]) -> str:
    """``rotorsid analyze OPTIONS``: the text of its summary.json."""

RecordOut = Tuple[
    List[str],
    List[Optional[str]],
    float,
    float,
    npt.NDArray[np.float64],
    str,
    Optional[str],
]

def simulate(options: Sequence[str]) -> RecordOut:
    """``rotorsid simulate --blade ... OPTIONS``: the record it writes as CSV."""

def read_record(path: str, time_tolerance: float) -> RecordOut:
    """Read a record file: names, units, dt [s], t0 [s], samples
    (n_samples x n_channels), metadata JSON text, source path."""
