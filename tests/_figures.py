"""What a written figure must hold: a PNG image of a real size with something drawn on it."""

from __future__ import annotations

import numpy as np
from matplotlib import image


def assert_figure(path, min_pixels=(200, 200)) -> np.ndarray:
    """``path`` decodes as a PNG at least ``min_pixels`` (width, height) large, and at least 2 %
    of its pixels (a sample of at most a million) differ from the background, its most common
    colour: axes, lines, text."""
    img = image.imread(str(path))
    height, width = img.shape[:2]
    assert width >= min_pixels[0] and height >= min_pixels[1], (width, height)
    channels = img.reshape(height * width, -1)
    sample = channels[:: max(1, len(channels) // 1_000_000)]
    levels = np.round(np.asarray(sample, dtype=np.float64) * 255).astype(np.int64)
    packed = levels @ (256 ** np.arange(levels.shape[1], dtype=np.int64))  # one integer per colour
    colours, counts = np.unique(packed, return_counts=True)
    drawn = 1 - counts.max() / len(packed)
    assert drawn > 0.02, f"{path}: only {drawn:.1%} of the pixels are drawn"
    return img
