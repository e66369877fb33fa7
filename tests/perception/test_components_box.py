"""The shortcuts of the perception pipeline give the same numbers as the long way
(issue 24): the connected components found on the bounding box of a mask's pixels are
OpenCV's over the whole image, bit for bit (labels, statistics, centroids), and a
frame's heights are the third coordinate of its point cloud."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from langrobot.perception.observe import _components


def whole_image(mask: np.ndarray) -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:
    return cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)


def random_mask(rng: np.random.Generator) -> np.ndarray:
    """Speckle in a box at an odd or even corner, with discs: many components, touching
    the box's edges, some at the image's border."""
    mask = np.zeros((480, 480), dtype=bool)
    y0, x0 = (int(v) for v in rng.integers(0, 320, 2))
    y1, x1 = y0 + int(rng.integers(1, 160)), x0 + int(rng.integers(1, 160))
    mask[y0:y1, x0:x1] = rng.random((y1 - y0, x1 - x0)) < rng.choice([0.05, 0.3, 0.6])
    yy, xx = np.ogrid[:480, :480]
    for _ in range(int(rng.integers(0, 6))):
        cy, cx, r = (int(v) for v in rng.integers(0, 480, 3))
        mask |= (yy - cy) ** 2 + (xx - cx) ** 2 < (r % 25 + 1) ** 2
    return mask


@pytest.mark.parametrize("seed", range(4))
def test_components_on_the_box_are_the_whole_images(seed):
    rng = np.random.default_rng(seed)
    for _ in range(25):
        mask = random_mask(rng)
        n, labels, stats, cents = _components(mask)
        want_n, want_labels, want_stats, want_cents = whole_image(mask)
        assert n == want_n
        assert np.array_equal(labels, want_labels)
        assert np.array_equal(stats[1:], want_stats[1:])
        assert np.array_equal(cents[1:], want_cents[1:])  # exact, not approximately


def test_an_empty_mask_has_only_the_background():
    n, labels, _stats, _cents = _components(np.zeros((48, 64), dtype=bool))
    assert n == 1 and not labels.any()


def test_heights_are_the_point_clouds_z(cell):
    frame = cell.capture()
    assert np.array_equal(frame.heights(), frame.point_cloud()[..., 2])
