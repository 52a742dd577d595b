"""Where the MJCF scene files live, from a wheel or an editable install alike."""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path


def asset_path(name: str) -> Path:
    """Absolute path of ``assets/<name>``; raises FileNotFoundError naming the file."""
    path = Path(str(files("slamgym.assets").joinpath(name)))
    if not path.is_file():
        raise FileNotFoundError(f"slamgym asset {name!r} not found at {path}")
    return path
