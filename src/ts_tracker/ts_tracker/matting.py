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
from the chroma alone.

An object's own colour is not one F: a face turned from the light is darker (a bottle's bottom
cap, a box's shaded side), and where such a face is only a band wide (the cap of a bottle lying
nearly along the line of sight), F is the mean of the lit core next to it and the dark pixel lies
far off the line from B to F, so the projection counts it as background. For a band pixel whose
colour the line leaves a residual of more than ``shade_residual`` (the metric's distance, colours
/ 255), ``c = alpha s F + (1 - alpha) B`` with a shade ``s`` in [``shade_min``, ``shade_max``]
is fitted instead (two linear unknowns, alpha s and alpha, in the same metric; s clipped, then
alpha projected for that s), and its alpha is taken where it is larger, or where the line's
alpha exceeds 1: a colour darker than F along the line is no mix of F and B, but a darker face
covering part of the pixel.

Nor is the background one colour where something thin lies behind the edge: the mean of a dark
stroke and a light wall is neither, and an edge pixel over the stroke, darker than that mean as
a green object is, counts as more object. With ``background_samples``, where the background's
luma varies within the window and an edge colour lies off the segment from the mean B to F,
the single background pixels 2 and 3 px away in 8 directions are tried as B, and the one whose
segment to F passes nearest the colour is taken if nearer than the mean's (a background chosen
by how well it explains the colour, as sampling-based matting does). No ROS, numpy and OpenCV.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence

import cv2
import numpy as np
from numpy.typing import NDArray

# F and B must differ by this much (8-bit RGB distance squared, here of colours / 255) for alpha
# to be estimated; nearer colours keep the soft membership
_MIN_CONTRAST2 = (30.0 / 255.0) ** 2
# the shaded model replaces the line's alpha only if it leaves this fraction of its squared
# residual or less
_EXPLAINED = 0.25
# an edge colour this far (Y, Cb, Cr alike, colours / 255) from the segment between the mean
# background and the object colour is matted against single background pixels instead
_SAMPLE_RESIDUAL = 0.03
# ... where the background's luma varies by more than this standard deviation (8-bit levels)
# within the window
_SAMPLE_LUMA_STD = 6.0
# where those are taken: 2 and 3 px from the edge pixel in 8 directions (dy, dx)
_SAMPLE_OFFSETS = np.array([(r * dy, r * dx) for r in (2, 3)
                            for dy, dx in ((-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1),
                                           (1, -1), (1, 0), (1, 1))])
# BGR -> Y, Cb, Cr (BT.601, JPEG's)
_BGR_TO_YCC = np.array([[0.114, 0.587, 0.299],
                        [0.5, -0.331264, -0.168736],
                        [-0.081312, -0.418688, 0.5]])


def linear_coverage(
    image_bgr: NDArray[np.uint8], weights: NDArray[np.float32], band_px: int = 2,
    window_px: int = 3, chroma_weight: float = 0.1, shade_min: float = 0.4,
    shade_max: float = 1.3, shade_residual: float = 0.03, background_samples: bool = True,
) -> NDArray[np.float32]:
    """Coverage in [0, 1] of the object whose soft membership in ``image_bgr`` (same ROI) is
    ``weights``: 1 in the core (membership >= 0.5 eroded by ``band_px``), 0 outside the core
    dilated by ``band_px``, and in the band between the matted alpha with F and B averaged over
    a (2 ``window_px`` + 1)^2 window and colour differences weighted by
    :func:`colour_metric` (``chroma_weight``), a shaded F where ``shade_min`` < ``shade_max``
    and the line leaves a residual above ``shade_residual``, single background pixels as B with
    ``background_samples`` where the background varies (module docstring). Pixels whose
    window has no core or no background, or whose F and B are too alike, keep their soft
    membership."""
    return linear_coverages([(image_bgr, weights)], band_px, window_px, chroma_weight,
                            shade_min, shade_max, shade_residual, background_samples)[0]


def linear_coverages(
    regions: Sequence[tuple[NDArray[np.uint8], NDArray[np.float32]]], band_px: int = 2,
    window_px: int = 3, chroma_weight: float = 0.1, shade_min: float = 0.4,
    shade_max: float = 1.3, shade_residual: float = 0.03, background_samples: bool = True,
) -> list[NDArray[np.float32]]:
    """:func:`linear_coverage` of each (``image_bgr``, ``weights``) of ``regions`` (e.g. the
    blobs of one view), the same coverages as one call each, in one pass: the regions are laid
    one below the other on a canvas, far enough apart that no filter reaches from one into the
    next, and every filter and every per-pixel step runs once over the canvas (a blob's box is a
    few thousand pixels, so one pass per blob would cost numpy's and OpenCV's per-call overhead
    several times over). Pixels of the canvas outside every region count as outside the image:
    the core is not eroded from there, nothing there is background."""
    gap = max(band_px, window_px, int(np.abs(_SAMPLE_OFFSETS).max()))
    heights = [w.shape[0] for _, w in regions]
    width = max(w.shape[1] for _, w in regions)
    rows = np.cumsum([0] + [h + gap for h in heights])
    image = np.zeros((int(rows[-1]) - gap, width, 3), np.uint8)
    weights = np.zeros(image.shape[:2], np.float32)
    outside = np.ones(image.shape[:2], np.uint8)
    for (region_image, region_weights), top in zip(regions, rows, strict=False):
        h, w = region_weights.shape
        image[top:top + h, :w] = region_image
        weights[top:top + h, :w] = region_weights
        outside[top:top + h, :w] = 0
    core = (weights >= 0.5).view(np.uint8)
    k = _kernel(band_px)
    inside = outside ^ 1
    inner = cv2.erode(core | outside, k)  # as beyond an image's border: no erosion from there
    inner &= inside
    outer = cv2.dilate(core, k)
    outer &= inside
    band = np.flatnonzero(outer - inner)  # neither core nor background (flat indices: fast)
    # the background: neither core, band nor outside any region
    outer ^= 1
    outer ^= outside
    if band.size:
        values = _matted(image, inner, outer, band, np.take(weights, band), window_px,
                         chroma_weight, shade_min, shade_max, shade_residual,
                         background_samples)
        coverage = inner.astype(np.float32)
        np.put(coverage, band, values)
        counts = np.bincount(np.searchsorted(rows, band // width, side='right') - 1,
                             minlength=len(regions))
    else:
        coverage, counts = inner, np.zeros(len(regions), int)
    # a region without band pixels (no core) keeps its soft membership
    return [coverage[top:top + w.shape[0], :w.shape[1]] if count else w
            for (_, w), top, count in zip(regions, rows, counts, strict=False)]


def _matted(image_bgr: NDArray[np.uint8], inner: NDArray[np.uint8],
            background: NDArray[np.uint8], band: NDArray[np.intp], soft: NDArray[np.float32],
            window_px: int, chroma_weight: float, shade_min: float, shade_max: float,
            shade_residual: float, background_samples: bool) -> NDArray[np.float32]:
    """The coverage of the ``band`` pixels (flat indices) of ``image_bgr`` between the core
    ``inner`` and the ``background`` (masks), their soft membership ``soft`` where they cannot
    be matted (:func:`linear_coverage`)."""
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
        for mask in (inner, background))
    # the colours scaled by 1/255 (the count channel sums 255 per pixel)
    F = core_sums[:3] / np.maximum(core_sums[3], 1e-3)
    B = background_sums[:3] / np.maximum(background_sums[3], 1e-3)
    d = F - B
    d_weighted = _metric32(chroma_weight) @ d
    colour = np.ascontiguousarray(np.take(image_bgr.reshape(-1, 3), band, axis=0).T)
    colour_minus_B = colour * np.float32(1.0 / 255.0) - B
    projection = (colour_minus_B * d_weighted).sum(0)
    alpha = projection / np.maximum((d * d_weighted).sum(0), 1e-12)
    if background_samples:
        # only where the background varies within the window can a single pixel of it
        # explain an edge colour better than its mean: luma variance of the background pixels
        luma = cv2.cvtColor(image_bgr, cv2.COLOR_BGR2GRAY)
        luma = cv2.bitwise_and(luma, luma, mask=background)
        sums = [np.take(f(luma, cv2.CV_32F, size, normalize=False,
                          borderType=cv2.BORDER_CONSTANT), band)
                for f in (cv2.boxFilter, cv2.sqrBoxFilter)]
        count = np.maximum(background_sums[3] * np.float32(1.0 / 255.0), np.float32(1.0))
        varied = sums[1] / count - (sums[0] / count) ** 2 > _SAMPLE_LUMA_STD ** 2
        sampled = _sampled_background(image_bgr, background, band, colour, F, B, varied)
        if sampled is not None:
            # those pixels matted again against their sampled background
            changed, B_changed = sampled
            B[:, changed] = B_changed
            d[:, changed] = F[:, changed] - B_changed
            d_weighted[:, changed] = _metric32(chroma_weight) @ d[:, changed]
            colour_minus_B[:, changed] = (colour[:, changed] * np.float32(1.0 / 255.0)
                                          - B_changed)
            projection[changed] = (colour_minus_B[:, changed] * d_weighted[:, changed]).sum(0)
            alpha[changed] = projection[changed] / np.maximum(
                (d[:, changed] * d_weighted[:, changed]).sum(0), 1e-12)
    if shade_min < shade_max:
        # the line's squared residual |c - alpha d|^2 = c.c - alpha (c.d) in the metric
        residual2 = ((_metric32(chroma_weight) @ colour_minus_B) * colour_minus_B).sum(0)
        residual2 -= alpha * projection
        off_line = np.flatnonzero(residual2 > shade_residual ** 2)
        if off_line.size:
            alpha = _shaded_alpha(alpha, off_line, residual2[off_line],
                                  colour_minus_B[:, off_line], F[:, off_line],
                                  B[:, off_line], chroma_weight, shade_min, shade_max)
    usable = ((np.minimum(core_sums[3], background_sums[3]) > 127.5)
              & ((d * d).sum(0) >= _MIN_CONTRAST2))
    return np.where(usable, np.clip(alpha, 0.0, 1.0), soft)


def _shaded_alpha(alpha: NDArray[np.float32], off_line: NDArray[np.intp],
                  residual2: NDArray[np.float32], colour_minus_B: NDArray[np.float32],
                  F: NDArray[np.float32], B: NDArray[np.float32], chroma_weight: float,
                  shade_min: float, shade_max: float) -> NDArray[np.float32]:
    """``alpha`` with its ``off_line`` entries (those whose line B-F leaves the squared residual
    ``residual2``) replaced by the alpha of the shaded model c - B = (alpha s) F - alpha B where
    that model explains the colour: the larger of the two, or the shaded one where the line's
    exceeds 1 (``colour_minus_B``, ``F``, ``B``: (3, m) channel-major,
    the off-line columns only). Computed in the metric's square-root space (Y, sqrt(w) Cb,
    sqrt(w) Cr), where its products are plain dot products."""
    vectors = _root_metric32(chroma_weight) @ np.stack([F, B, colour_minus_B])  # (3, 3, m)
    # every dot product of f, b, c per column (one product for the few columns)
    gram = (vectors[:, None] * vectors[None]).sum(2)
    ff, fb, fc, bb, bc, cc = (gram[0, 0], gram[0, 1], gram[0, 2], gram[1, 1], gram[1, 2],
                              gram[2, 2])
    # normal equations of c = u f - alpha b in (u, alpha); u = alpha s
    det = ff * bb - fb * fb
    solvable = det > 1e-6 * ff * bb  # f and b not parallel in the metric
    one = np.float32(1.0)
    det = np.where(solvable, det, one)
    u = (bb * fc - fb * bc) / det
    alpha_free = (fb * fc - ff * bc) / det
    lit = np.abs(alpha_free) > 1e-3
    # float32 bounds: np.clip with Python floats would make everything after float64
    shade = np.minimum(np.maximum(np.where(lit, u / np.where(lit, alpha_free, one), one),
                                  np.float32(shade_min)), np.float32(shade_max))
    # alpha on the line from b to shade f, and what it leaves unexplained
    line_c = shade * fc - bc
    line2 = shade * (shade * ff - 2 * fb) + bb
    shaded = line_c / np.maximum(line2, np.float32(1e-12))
    rest2 = cc - shaded * line_c
    # only where a shade explains the colour (a background mean that mixes two backgrounds
    # leaves the colour off both models)
    take = solvable & (rest2 < _EXPLAINED * residual2)
    out = alpha.copy()
    # a colour beyond F on the line (alpha > 1) is no mix of F and B at all: there the shaded
    # model's alpha stands (a darker face covering part of the pixel), elsewhere the larger one
    line = alpha[off_line]
    out[off_line] = np.where(take, np.where(line > 1.0, shaded, np.maximum(line, shaded)), line)
    return out


def _sampled_background(
    image_bgr: NDArray[np.uint8], background: NDArray[np.uint8], band: NDArray[np.intp],
    colour: NDArray[np.float32], F: NDArray[np.float32], B: NDArray[np.float32],
    varied: NDArray[np.bool_],
) -> tuple[NDArray[np.intp], NDArray[np.float32]] | None:
    """For the ``band`` pixels (flat indices; colour (3, n), 8-bit; object and mean
    background ``F``, ``B`` (3, n), colours / 255) whose background ``varied`` and whose colour
    lies more than ``_SAMPLE_RESIDUAL`` from the segment B-F: the single ``background`` pixel 2
    or 3 px away in one of 8 directions whose segment to F passes nearest the colour, where
    nearer than the mean's. Distances in Y, Cb, Cr weighed alike: which background lies behind
    an edge pixel is a question of hue as much as of luma. Returns (indices into ``band``, their
    backgrounds (3, m)) or None."""
    candidates = np.flatnonzero(varied)
    if candidates.size == 0:
        return None
    root = _root_metric32(1.0)
    c = root @ (colour[:, candidates] * np.float32(1.0 / 255.0))
    f = root @ F[:, candidates]
    residual = _line_residual2(c, f, root @ B[:, candidates])
    off = np.flatnonzero(residual > _SAMPLE_RESIDUAL ** 2)
    if off.size == 0:
        return None
    suspect = candidates[off]
    c, f, residual = c[:, off], f[:, off], residual[off]
    h, w = background.shape
    ys, xs = np.divmod(band[suspect], w)
    y = ys[None] + _SAMPLE_OFFSETS[:, :1]
    x = xs[None] + _SAMPLE_OFFSETS[:, 1:]
    inside = (y >= 0) & (y < h) & (x >= 0) & (x < w)
    index = np.where(inside, y * w + x, 0)
    valid = inside & (np.take(background.ravel(), index) > 0)
    # candidate backgrounds, colours / 255, (K, m, 3) and in the metric's root space (3, K, m)
    samples = np.take(image_bgr.reshape(-1, 3), index, axis=0).astype(np.float32)
    samples *= np.float32(1.0 / 255.0)
    rooted = np.moveaxis(samples @ root.T, -1, 0)
    sample_residual = _line_residual2(c[:, None], f[:, None], rooted)
    sample_residual[~valid] = np.inf
    best = np.argmin(sample_residual, axis=0)
    columns = np.arange(suspect.size)
    better = np.flatnonzero(sample_residual[best, columns] < residual)
    if better.size == 0:
        return None
    return suspect[better], np.ascontiguousarray(samples[best[better], better].T)


def _line_residual2(c: NDArray[np.float32], f: NDArray[np.float32], b: NDArray[np.float32]
                    ) -> NDArray[np.float32]:
    """Squared distance of colour ``c`` from the segment b-f (alpha clipped to [0, 1]); channel
    first arrays (3, ...) that broadcast."""
    d0, d1, d2 = f[0] - b[0], f[1] - b[1], f[2] - b[2]
    e0, e1, e2 = c[0] - b[0], c[1] - b[1], c[2] - b[2]
    alpha = np.clip((e0 * d0 + e1 * d1 + e2 * d2)
                    / np.maximum(d0 * d0 + d1 * d1 + d2 * d2, np.float32(1e-12)),
                    np.float32(0.0), np.float32(1.0))
    e0 -= alpha * d0
    e1 -= alpha * d1
    e2 -= alpha * d2
    return e0 * e0 + e1 * e1 + e2 * e2


@functools.lru_cache(maxsize=8)
def colour_metric(chroma_weight: float) -> NDArray[np.float64]:
    """(3, 3) metric W on BGR differences: d^T W d = dY^2 + chroma_weight (dCb^2 + dCr^2)."""
    return _BGR_TO_YCC.T @ np.diag([1.0, chroma_weight, chroma_weight]) @ _BGR_TO_YCC


@functools.lru_cache(maxsize=8)
def _metric32(chroma_weight: float) -> NDArray[np.float32]:
    return colour_metric(chroma_weight).astype(np.float32)


@functools.lru_cache(maxsize=8)
def _root_metric32(chroma_weight: float) -> NDArray[np.float32]:
    """L with L^T L = :func:`colour_metric` (BGR -> Y, sqrt(w) Cb, sqrt(w) Cr)."""
    root = np.diag([1.0, np.sqrt(chroma_weight), np.sqrt(chroma_weight)])
    return (root @ _BGR_TO_YCC).astype(np.float32)


@functools.lru_cache(maxsize=8)
def _kernel(band_px: int) -> NDArray[np.uint8]:
    return cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * band_px + 1, 2 * band_px + 1))
