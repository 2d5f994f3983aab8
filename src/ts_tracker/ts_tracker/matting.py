"""Local colour matting of a blob's edge: membership that is linear in the pixel's coverage.

An edge pixel that the object covers by a fraction alpha has the colour
``c = alpha F + (1 - alpha) B`` (the renderer's antialiasing, the lens blur and JPEG's
chroma filtering all mix linearly in the 8-bit values), with F the object's colour and B the
background's next to it. The HSV ramps of :func:`ts_tracker.segmentation.soft_membership` are
not linear in alpha, and how far they are off depends on B: a green bottle half over a violet box
is grey (membership 0), half over the grey room about 0.3, so the silhouette shrinks on the
violet side only, in one view only when the two views see different things behind an end. Here
F and B are estimated per pixel as the mean colours of the nearby object core and nearby
background (box filters over masks), and ``alpha = (c - B) . (F - B) / |F - B|^2`` (the
projection onto the line between the two colours, as in closed-form local matting). A linear
membership keeps the silhouette's moments through any symmetric blur.

The projection is a weighted least-squares estimate of alpha, and its weights are those of the
errors of a JPEG-compressed colour: JPEG keeps the luma Y at full resolution but the chroma Cb, Cr
at half resolution in both directions (4:2:0), quantised more coarsely, and the decoder
interpolates them, which moves a chroma edge by up to a pixel depending on where it falls on the
2-pixel chroma grid (an olive box on a brown table, bench scene: the blue channel's edge about
a pixel outside the green's on one side, a fraction of that on the other). So the colour
difference is measured in Y, Cb, Cr (BT.601, as in JPEG) with the chroma weighted by
``chroma_weight`` (1: luma and chroma alike); an edge with no luma contrast still gets its alpha
from the chroma alone. No ROS, numpy and OpenCV.
"""

from __future__ import annotations

import functools

import cv2
import numpy as np
from numpy.typing import NDArray

# F and B must differ by this much (8-bit RGB distance squared, here of colours / 255) for alpha
# to be estimated; nearer colours keep the soft membership
_MIN_CONTRAST2 = (30.0 / 255.0) ** 2
# BGR -> Y, Cb, Cr (BT.601, JPEG's)
_BGR_TO_YCC = np.array([[0.114, 0.587, 0.299],
                        [0.5, -0.331264, -0.168736],
                        [-0.081312, -0.418688, 0.5]])


def linear_coverage(
    image_bgr: NDArray[np.uint8], weights: NDArray[np.float32], band_px: int = 2,
    window_px: int = 3, chroma_weight: float = 0.1,
) -> NDArray[np.float32]:
    """Coverage in [0, 1] of the object whose soft membership in ``image_bgr`` (same ROI) is
    ``weights``: 1 in the core (membership >= 0.5 eroded by ``band_px``), 0 outside the core
    dilated by ``band_px``, and in the band between the matted alpha with F and B averaged over
    a (2 ``window_px`` + 1)^2 window and colour differences weighted by
    :func:`colour_metric` (``chroma_weight``). Pixels whose window has no core or no
    background, or whose F and B are too alike, keep their soft membership."""
    core = (weights >= 0.5).view(np.uint8)
    k = _kernel(band_px)
    inner = cv2.erode(core, k)
    outer = cv2.dilate(core, k)
    band = np.flatnonzero(outer - inner)  # neither core nor background (flat indices: fast)
    if band.size == 0:
        return weights
    outer ^= 1  # now the background
    # box sums of [colour, 255] over the core's and the background's pixels, per band pixel;
    # the arithmetic below runs channel-major (4, n) in float32 (the coverage's own precision),
    # which numpy vectorises far better than (n, 3) rows
    bgra = cv2.cvtColor(image_bgr, cv2.COLOR_BGR2BGRA)
    size = (2 * window_px + 1, 2 * window_px + 1)
    core_sums, background_sums = (
        np.ascontiguousarray(np.take(
            cv2.boxFilter(cv2.bitwise_and(bgra, bgra, mask=mask), cv2.CV_32F, size,
                          normalize=False, borderType=cv2.BORDER_CONSTANT).reshape(-1, 4),
            band, axis=0).T)
        for mask in (inner, outer))
    # the colours scaled by 1/255 (the count channel sums 255 per pixel)
    F = core_sums[:3] / np.maximum(core_sums[3], 1e-3)
    B = background_sums[:3] / np.maximum(background_sums[3], 1e-3)
    d = F - B
    d_weighted = _metric32(chroma_weight) @ d
    colour = np.ascontiguousarray(np.take(image_bgr.reshape(-1, 3), band, axis=0).T)
    colour_minus_B = colour * np.float32(1.0 / 255.0) - B
    alpha = (colour_minus_B * d_weighted).sum(0) / np.maximum((d * d_weighted).sum(0), 1e-12)
    usable = ((np.minimum(core_sums[3], background_sums[3]) > 127.5)
              & ((d * d).sum(0) >= _MIN_CONTRAST2))
    out = inner.astype(np.float32)
    np.put(out, band, np.where(usable, np.clip(alpha, 0.0, 1.0), np.take(weights, band)))
    return out


@functools.lru_cache(maxsize=8)
def colour_metric(chroma_weight: float) -> NDArray[np.float64]:
    """(3, 3) metric W on BGR differences: d^T W d = dY^2 + chroma_weight (dCb^2 + dCr^2)."""
    return _BGR_TO_YCC.T @ np.diag([1.0, chroma_weight, chroma_weight]) @ _BGR_TO_YCC


@functools.lru_cache(maxsize=8)
def _metric32(chroma_weight: float) -> NDArray[np.float32]:
    return colour_metric(chroma_weight).astype(np.float32)


@functools.lru_cache(maxsize=8)
def _kernel(band_px: int) -> NDArray[np.uint8]:
    return cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * band_px + 1, 2 * band_px + 1))

