"""What a written figure must hold: a PNG image of a real size with something drawn on it."""

from __future__ import annotations

import numpy as np
from matplotlib import image


def assert_figure(path, min_pixels=(200, 200)) -> np.ndarray:
    """``path`` decodes as a PNG at least ``min_pixels`` (width, height) large, and at least 2 %
    of its pixels differ from the background (the most common colour): axes, lines, text."""
    img = image.imread(str(path))
    height, width = img.shape[:2]
    assert width >= min_pixels[0] and height >= min_pixels[1], (width, height)
    flat = img.reshape(-1, img.shape[-1]) if img.ndim == 3 else img.reshape(-1, 1)
    colours, counts = np.unique(np.round(flat, 3), axis=0, return_counts=True)
    background = colours[np.argmax(counts)]
    drawn = np.any(np.abs(np.round(flat, 3) - background) > 1e-3, axis=1).mean()
    assert drawn > 0.02, f"{path}: only {drawn:.1%} of the pixels are drawn"
    return img
