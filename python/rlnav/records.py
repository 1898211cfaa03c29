"""Episode records, their metrics and figures (trajectory plots, time series) from Python."""

from __future__ import annotations

import os
from typing import Sequence

import numpy as np

from rlnav import _rlnav

EpisodeRecord = _rlnav.EpisodeRecord


def read_record(directory: str | os.PathLike) -> _rlnav.EpisodeRecord:
    """A record directory written by ``rlnav run``/``eval`` or :meth:`EpisodeRecord.write`."""
    return _rlnav.read_record(os.fspath(directory))


def metrics(records: Sequence[_rlnav.EpisodeRecord], robot: str = "") -> dict:
    """The aggregate metrics of ``records`` (metrics.json keys) for ``robot`` (default: the
    only agent)."""
    return _rlnav.aggregate_metrics(list(records), robot)


def _records(records) -> list:
    if isinstance(records, _rlnav.EpisodeRecord):
        return [records]
    return [read_record(r) if isinstance(r, (str, os.PathLike)) else r for r in records]


def _save(image: np.ndarray, path: str | os.PathLike | None) -> np.ndarray:
    if path is not None:
        _rlnav.write_png(image, os.fspath(path))
    return image


def trajectory_image(
    records,
    labels: Sequence[str] = (),
    path: str | os.PathLike | None = None,
    size: tuple[int, int] = (1200, 900),
) -> np.ndarray:
    """The trajectory plot of one or more records (or record directories) as an (H, W, 3)
    uint8 array; also written as PNG to ``path`` if given."""
    image = _rlnav.trajectory_plot(_records(records), list(labels), size[0], size[1])
    return _save(image, path)


def time_series_image(
    records,
    labels: Sequence[str] = (),
    panels: Sequence[str] = (),
    path: str | os.PathLike | None = None,
    size: tuple[int, int] = (1200, 900),
) -> np.ndarray:
    """Stacked time series (panels among x, y, theta, v, omega, x_rel, y_rel, theta_rel) of the
    records as an (H, W, 3) uint8 array; also written as PNG to ``path`` if given."""
    image = _rlnav.time_series_plot(_records(records), list(labels), list(panels), size[0], size[1])
    return _save(image, path)
