"""Linear coverage of edge pixels (ts_tracker.matting) against backgrounds of any colour."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from ts_tracker.matting import linear_coverage, linear_coverages
from ts_tracker.segmentation import (
    ObjectColour,
    SegmentationConfig,
    ViewSegmenter,
    blob_from_mask,
    soft_membership,
)

GREEN_BGR = np.array([40.0, 170.0, 50.0])
GREEN_HSV = (((45, 100, 50), (80, 255, 255)),)


def _disc_over_two_backgrounds(centre: tuple[float, float], radius: float,
                               left_bgr: tuple[int, int, int], right_bgr: tuple[int, int, int],
                               size: int = 64, samples: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """A green disc rendered with exact-ish coverage (samples^2 subpixels per pixel) over a
    background whose left half is ``left_bgr`` and right half ``right_bgr``; also the true
    coverage."""
    offsets = (np.arange(samples) + 0.5) / samples
    yy, xx = np.mgrid[0:size, 0:size]
    coverage = np.zeros((size, size))
    for oy in offsets:
        for ox in offsets:
            coverage += (xx + ox - centre[0]) ** 2 + (yy + oy - centre[1]) ** 2 <= radius ** 2
    coverage /= samples * samples
    background = np.where((xx < size // 2)[..., None], np.array(left_bgr, float),
                          np.array(right_bgr, float))
    image = coverage[..., None] * GREEN_BGR + (1.0 - coverage[..., None]) * background
    return np.clip(np.round(image), 0, 255).astype(np.uint8), coverage


def test_coverage_is_linear_whatever_the_background() -> None:
    # the right half violet (green and violet mix to grey: the HSV ramps give such pixels almost
    # no weight), the left half a bright grey
    image, truth = _disc_over_two_backgrounds((31.3, 30.6), 14.2, (200, 200, 200), (150, 60, 140))
    hsv = cv2.cvtColor(image, cv2.COLOR_BGR2HSV)
    soft = soft_membership(hsv, GREEN_HSV, 15.0, 20.0)
    edge = (truth > 0.0) & (truth < 1.0)
    near_edge = cv2.dilate(edge.astype(np.uint8), np.ones((7, 7), np.uint8)) > 0
    # weighing luma and chroma alike, every edge pixel is within 0.08 of its coverage
    plain = linear_coverage(image, soft, chroma_weight=1.0)
    assert np.abs(plain - truth).max() < 0.08
    matted = linear_coverage(image, soft)
    assert np.abs(matted - truth)[~near_edge].max() < 1e-6
    # weighted towards luma, only the pixels whose window straddles the two backgrounds (the
    # background mean is then a mix of grey and violet, far off in luma) are worse
    straddling = np.broadcast_to(np.abs(np.arange(64)[None, :] - 31.5) < 6.0, truth.shape)
    assert np.abs(matted - truth)[~straddling].max() < 0.03
    # the soft membership is far off on the violet side, and the matting fixes the centroid
    violet_edge = edge & (np.arange(64)[None, :] >= 32)
    assert np.abs(soft - truth)[violet_edge].mean() > 0.2
    true_blob = blob_from_mask(truth.astype(np.float32), (0, 0))
    soft_blob = blob_from_mask(soft, (0, 0))
    matted_blob = blob_from_mask(matted, (0, 0))
    assert np.linalg.norm(soft_blob.centroid - true_blob.centroid) > 0.1
    assert np.linalg.norm(matted_blob.centroid - true_blob.centroid) < 0.02
    assert abs(matted_blob.area - true_blob.area) < 0.01 * true_blob.area


def test_a_background_like_the_object_keeps_the_soft_membership() -> None:
    # F and B too alike to tell apart: the band keeps the soft membership
    image, _ = _disc_over_two_backgrounds((31.0, 31.0), 12.0, (45, 160, 55), (45, 160, 55))
    soft = np.zeros((64, 64), np.float32)
    soft[20:43, 20:43] = 1.0
    soft[19, 20:43] = 0.4
    matted = linear_coverage(image, soft)
    assert matted[19, 30] == np.float32(0.4)


@pytest.mark.parametrize('edge_ramp', [0.0, 15.0])
def test_segmenter_linear_edges_recover_the_centroid(edge_ramp: float) -> None:
    # with the binary mask of the built-in defaults (edge_ramp 0) as well as the soft one
    image, truth = _disc_over_two_backgrounds((31.3, 30.6), 14.2, (200, 200, 200), (150, 60, 140))
    image = cv2.copyMakeBorder(image, 40, 40, 40, 40, cv2.BORDER_REPLICATE)
    green = ObjectColour('green', GREEN_HSV, min_area_px=40.0)
    true_centroid = blob_from_mask(truth.astype(np.float32), (40, 40)).centroid
    config = SegmentationConfig(edge_ramp=edge_ramp, hue_ramp=20.0 if edge_ramp else 0.0,
                                linear_edges=True)
    blob = ViewSegmenter([green], config).detect(image).blobs['green'][0]
    assert np.linalg.norm(blob.centroid - true_centroid) < 0.03


def test_segmenter_linear_edges_moves_the_centroid_back() -> None:
    image, truth = _disc_over_two_backgrounds((31.3, 30.6), 14.2, (200, 200, 200), (150, 60, 140))
    image = cv2.copyMakeBorder(image, 40, 40, 40, 40, cv2.BORDER_REPLICATE)
    green = ObjectColour('green', GREEN_HSV, min_area_px=40.0)
    true_centroid = blob_from_mask(truth.astype(np.float32), (40, 40)).centroid
    errors = {}
    for linear in (False, True):
        config = SegmentationConfig(edge_ramp=15.0, hue_ramp=20.0, linear_edges=linear)
        blob = ViewSegmenter([green], config).detect(image).blobs['green'][0]
        errors[linear] = float(np.linalg.norm(blob.centroid - true_centroid))
    assert errors[False] > 0.1
    assert errors[True] < 0.03


def _square_through_jpeg(x0: float, y0: float, rng: np.random.Generator) -> np.ndarray:
    """A 24 x 30 px olive square (BGR 22, 136, 153) at (x0, y0) over a brown table (88, 107,
    124) of about the same luma, blurred (sigma 0.6 px), with noise, through JPEG 75 (4:2:0)."""
    samples, size = 8, 96
    offsets = (np.arange(samples) + 0.5) / samples
    yy, xx = np.mgrid[0:size, 0:size]
    coverage = np.zeros((size, size))
    for oy in offsets:
        for ox in offsets:
            coverage += ((xx + ox >= x0) & (xx + ox < x0 + 24.0)
                         & (yy + oy >= y0) & (yy + oy < y0 + 30.0))
    coverage = coverage[..., None] / samples ** 2
    image = coverage * np.array([22.0, 136.0, 153.0]) + (1.0 - coverage) * np.array(
        [88.0, 107.0, 124.0])
    image = cv2.GaussianBlur(image, (0, 0), 0.6) + rng.normal(0.0, 1.5, image.shape)
    _, jpeg = cv2.imencode('.jpg', np.clip(np.round(image), 0, 255).astype(np.uint8),
                           [cv2.IMWRITE_JPEG_QUALITY, 75])
    return cv2.imdecode(jpeg, cv2.IMREAD_COLOR)


def test_luma_weighted_matting_is_nearer_the_centroid_through_jpeg() -> None:
    # JPEG's half-resolution chroma moves a chroma edge depending on where it falls on the
    # chroma grid; an object with little luma contrast is then placed better when the matting
    # trusts luma more than chroma
    yellow = ObjectColour('yellow', (((20, 120, 80), (35, 255, 255)),), min_area_px=40.0)
    rng = np.random.default_rng(0)
    errors: dict[float, list[np.ndarray]] = {1.0: [], 0.1: []}
    for _ in range(24):
        x0, y0 = 30.0 + rng.uniform(0.0, 2.0), 28.0 + rng.uniform(0.0, 2.0)
        image = _square_through_jpeg(x0, y0, rng)
        true_centroid = np.array([x0 + 11.5, y0 + 14.5])  # pixel centres at integers
        for weight, found in errors.items():
            config = SegmentationConfig(edge_ramp=15.0, hue_ramp=20.0, linear_edges=True,
                                        chroma_weight=weight)
            blob = ViewSegmenter([yellow], config).detect(image).blobs['yellow'][0]
            found.append(blob.centroid - true_centroid)
    rms = {w: float(np.sqrt(np.mean(np.square(e)))) for w, e in errors.items()}
    assert rms[0.1] < 0.8 * rms[1.0]


def _bar_with_a_face(lit_end: float, face: float, shade: float,
                     background_bgr: tuple[float, float, float], size: int = 48,
                     samples: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """A green bar lit up to ``lit_end`` whose end face, ``face`` px wide, is at ``shade`` of
    the lit colour, over ``background_bgr``; also the true coverage."""
    offsets = (np.arange(samples) + 0.5) / samples
    yy, xx = np.mgrid[0:size, 0:size]
    lit = np.zeros((size, size))
    dark = np.zeros((size, size))
    for oy in offsets:
        for ox in offsets:
            x, y = xx + ox, yy + oy
            inside = (y >= 16.0) & (y <= 32.0) & (x >= 6.0)
            lit += inside & (x < lit_end)
            dark += inside & (x >= lit_end) & (x < lit_end + face)
    lit, dark = lit / samples ** 2, dark / samples ** 2
    image = (lit[..., None] * GREEN_BGR + dark[..., None] * shade * GREEN_BGR
             + (1.0 - lit - dark)[..., None] * np.array(background_bgr))
    return np.clip(np.round(image), 0, 255).astype(np.uint8), lit + dark


def test_a_dark_face_a_band_wide_counts_as_object() -> None:
    # a green bar lit from the side whose end face, 1.6 px wide, is at half the lit colour (a
    # bottle's bottom cap turned from the light), over a brown table of about the bar's luma:
    # against the lit core's colour alone that face looks like background
    image, truth = _bar_with_a_face(30.3, 1.6, 0.5, (70.0, 110.0, 150.0))
    soft = soft_membership(cv2.cvtColor(image, cv2.COLOR_BGR2HSV), GREEN_HSV, 15.0, 20.0)
    rows = slice(19, 30)  # away from the bar's long edges
    # the area right of x = 29 along each row: where the bar ends, 2.9 px of it
    one_colour = linear_coverage(image, soft, shade_min=1.0, shade_max=1.0,
                                 background_samples=False)[rows, 29:].sum(1)
    shaded = linear_coverage(image, soft, background_samples=False)[rows, 29:].sum(1)
    true_end = truth[rows, 29:].sum(1)
    assert np.abs(one_colour - true_end).max() > 0.5  # the dark face lost
    assert np.abs(shaded - true_end).max() < 0.2
    # no background pixel explains the face better than the table does
    sampled = linear_coverage(image, soft)[rows, 29:].sum(1)
    assert np.abs(sampled - true_end).max() < 0.2


@pytest.mark.parametrize(('lit_end', 'face', 'pure'), [
    (30.3, 0.5, True), (30.6, 1.2, True), (30.9, 0.8, True),
    (30.3, 0.8, False), (30.6, 0.5, False), (30.9, 1.2, False)])
def test_a_face_darker_than_the_object_covering_part_of_a_pixel(lit_end: float, face: float,
                                                                 pure: bool) -> None:
    # the pixel that the dark face covers only in part (the rest light wall) is darker than the
    # lit bar, beyond F on the line from B: clipped to 1 it would count as fully covered (0.25
    # px too long an end); the shaded model's alpha there is the face's share
    image, truth = _bar_with_a_face(lit_end, face, 0.45, (190.0, 190.0, 190.0))
    soft = soft_membership(cv2.cvtColor(image, cv2.COLOR_BGR2HSV), GREEN_HSV, 15.0, 20.0)
    rows = slice(19, 30)
    error = (linear_coverage(image, soft)[rows, 25:].sum(1) - truth[rows, 25:].sum(1)).mean()
    # right where that pixel is a fair share of face; where the face leaves only a sliver in
    # the next pixel (its colour near the wall's, on the line) the end stays about 0.1 px long
    assert abs(error) < (0.02 if pure else 0.15)


def test_shading_leaves_a_lit_edge_alone() -> None:
    # an edge between the object's own colour and the background is on the line, so the shaded
    # model is not used: the same coverage except where the background window straddles the two
    # backgrounds (its mean is off), and there not worse on average
    image, truth = _disc_over_two_backgrounds((31.3, 30.6), 14.2, (200, 200, 200), (150, 60, 140))
    soft = soft_membership(cv2.cvtColor(image, cv2.COLOR_BGR2HSV), GREEN_HSV, 15.0, 20.0)
    plain = linear_coverage(image, soft, shade_min=1.0, shade_max=1.0)
    shaded = linear_coverage(image, soft)
    straddling = np.broadcast_to(np.abs(np.arange(64)[None, :] - 31.5) < 6.0, truth.shape)
    assert np.abs(shaded - plain)[~straddling].max() < 1e-6
    edge = (truth > 0.0) & (truth < 1.0) & straddling
    assert np.abs(shaded - truth)[edge].mean() <= np.abs(plain - truth)[edge].mean()


def _bar_across_a_stroke(top: float, stroke: tuple[float, float], size: tuple[int, int] = (64, 80),
                         samples: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """A green bar whose top edge at ``top`` crosses a dark grey vertical stroke (columns
    ``stroke``) on a light grey wall, blurred 0.7 px; also the true (blurred) coverage."""
    h, w = size
    offsets = (np.arange(samples) + 0.5) / samples
    yy, xx = np.mgrid[0:h, 0:w]
    bar = np.zeros((h, w))
    dark = np.zeros((h, w))
    for oy in offsets:
        for ox in offsets:
            x, y = xx + ox, yy + oy
            bar += (x >= 10.2) & (x <= 60.6) & (y >= top) & (y <= 40.7)
            dark += (x >= stroke[0]) & (x <= stroke[1])
    bar, dark = bar / samples ** 2, dark / samples ** 2
    wall = dark[..., None] * 70.0 + (1.0 - dark[..., None]) * 190.0
    image = cv2.GaussianBlur(bar[..., None] * GREEN_BGR + (1.0 - bar[..., None]) * wall,
                             (0, 0), 0.7)
    return np.clip(np.round(image), 0, 255).astype(np.uint8), cv2.GaussianBlur(bar, (0, 0), 0.7)


@pytest.mark.parametrize('top', [20.0, 20.3, 20.6, 20.85])
@pytest.mark.parametrize('stroke', [(30.0, 32.0), (30.4, 33.4)])
def test_background_samples_see_a_stroke_behind_an_edge(top: float,
                                                        stroke: tuple[float, float]) -> None:
    # where the edge crosses the stroke its pixels mix the bar with dark grey, but the mean
    # background of their window mixes the stroke with the light wall: darker than that mean,
    # they look like more bar. The single background pixels up the stroke explain them.
    image, truth = _bar_across_a_stroke(top, stroke)
    soft = soft_membership(cv2.cvtColor(image, cv2.COLOR_BGR2HSV), GREEN_HSV, 15.0, 20.0)
    on_stroke = slice(int(stroke[0]), int(np.ceil(stroke[1])))
    top_edge = slice(12, 28)
    # one colour for the bar (no shaded model), so that only the background differs
    mean = linear_coverage(image, soft, shade_min=1.0, shade_max=1.0, background_samples=False)
    sampled = linear_coverage(image, soft, shade_min=1.0, shade_max=1.0)
    # the top edge's position per column: the area above row 28 against the truth's
    assert np.abs((mean - truth)[top_edge, on_stroke].sum(0)).max() > 0.8
    assert np.abs((sampled - truth)[top_edge, on_stroke].sum(0)).max() < 0.4
    # on the plain wall the same coverage
    away = slice(14, 26)
    assert np.abs(sampled - mean)[:, away].max() < 1e-6


def test_background_samples_leave_an_edge_over_a_plain_wall() -> None:
    # a uniform background: every sample is the mean's colour, so nothing changes
    image, truth = _disc_over_two_backgrounds((31.3, 30.6), 14.2, (200, 200, 200), (200, 200, 200))
    soft = soft_membership(cv2.cvtColor(image, cv2.COLOR_BGR2HSV), GREEN_HSV, 15.0, 20.0)
    sampled = linear_coverage(image, soft)
    assert np.abs(sampled - linear_coverage(image, soft, background_samples=False)).max() < 0.02
    assert np.abs(sampled - truth).max() < 0.08


def test_regions_matted_together_are_matted_as_alone() -> None:
    # the segmenter mats all blobs of a view in one call, on one canvas: the regions must not
    # mix (a stroke behind an edge sampled in the third region, after two others of other
    # sizes; a region without band; discs cut by their region's border on every side, whose
    # cores must not be eroded from beyond it)
    disc, truth = _disc_over_two_backgrounds((31.3, 30.6), 14.2, (200, 200, 200),
                                             (150, 60, 140))
    # a paler inside (membership 0.5-1): a core eroded from beyond the border would show
    pale = disc.copy()
    pale[truth > 0.99] = (100, 170, 105)
    bar, _ = _bar_across_a_stroke(20.3, (30.4, 33.4))
    face, _ = _bar_with_a_face(30.6, 0.8, 0.45, (190.0, 190.0, 190.0))
    plain = np.full((10, 12, 3), 90, np.uint8)
    images = [disc, face[3:, 5:], np.ascontiguousarray(bar[:, 2:70]), plain, pale[25:, :40],
              pale[:38, 20:], bar]
    softs = [soft_membership(cv2.cvtColor(np.ascontiguousarray(i), cv2.COLOR_BGR2HSV),
                             GREEN_HSV, 15.0, 20.0) for i in images]
    alone = [linear_coverage(i, s) for i, s in zip(images, softs, strict=True)]
    together = linear_coverages(list(zip(images, softs, strict=True)))
    assert np.abs(alone[2] - linear_coverage(images[2], softs[2], background_samples=False)
                  ).max() > 0.05  # the samples are taken there
    for a, t in zip(alone, together, strict=True):
        assert a.shape == t.shape
        assert np.array_equal(a, t)
