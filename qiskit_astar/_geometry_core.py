"""Compiled loops of the geometry (numba, cached on disk): distances to axis-aligned rectangles."""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def rectangle_distances(xy, boxes):
    """``(N, M)`` Euclidean distances of ``N`` points to ``M`` closed rectangles
    ``(xmin, ymin, xmax, ymax)``: 0 on or inside one. The same arithmetic as numpy's
    ``hypot(max(max(xmin - x, x - xmax), 0), ...)``, element by element, in one pass.
    """
    out = np.empty((xy.shape[0], boxes.shape[0]))
    for i in range(xy.shape[0]):
        x, y = xy[i, 0], xy[i, 1]
        for j in range(boxes.shape[0]):
            dx = max(max(boxes[j, 0] - x, x - boxes[j, 2]), 0.0)
            dy = max(max(boxes[j, 1] - y, y - boxes[j, 3]), 0.0)
            out[i, j] = math.hypot(dx, dy)
    return out
