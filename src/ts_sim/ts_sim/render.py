"""Software renderer of the simulated scene (numpy + OpenCV drawing, no ROS).

The scene is a room with a textured back wall, floor and table (world-fixed planes, so the
background moves correctly when the head turns) and the coloured objects: boxes, cylinders, a
basket-like open container and a bottle (a surface of revolution with shoulder and neck). Every
object face is a planar convex polygon, drawn with OpenCV into a crop and depth-tested per pixel
against a z-buffer, so occlusion between objects (and inside the basket) follows the true depth.
Faces are Lambert-shaded; the image is blurred slightly (optics) and gets Gaussian sensor noise;
JPEG artefacts come from the compressed image topic. Projection uses the camera's K and D
(``ts_tracker.camera_model``), so the lens distortion in the images matches the CameraInfo.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from ts_sim.errors import RenderError
from ts_sim.shapes import BOTTLE_PROFILE, bottom_below_reference
from ts_tracker.camera_model import PinholeCamera, invert_transform

Array = NDArray[np.float64]

# Base colours (BGR, 0..255) of the object colour names; saturated, as coloured toys are.
COLOURS_BGR: dict[str, tuple[int, int, int]] = {
    'red': (38, 34, 200),
    'green': (60, 165, 40),
    'blue': (190, 85, 25),
    'yellow': (30, 200, 225),
    'orange': (20, 120, 235),
    'magenta': (180, 40, 190),
    'cyan': (200, 190, 30),
}
LIGHT_DIRECTION = np.array([-0.45, 0.3, 0.85]) / np.linalg.norm([-0.45, 0.3, 0.85])
AMBIENT = 0.42
DIFFUSE = 0.58
NEAR = 0.05


@dataclass(frozen=True)
class Face:
    """A planar convex polygon in the object frame; ``shade`` scales its albedo."""

    vertices: Array  # (k, 3)
    normal: Array  # (3,) outward unit normal
    shade: float = 1.0


@dataclass(frozen=True)
class SceneObject:
    """An object to draw: its faces (object frame), colour and pose in world."""

    name: str
    faces: tuple[Face, ...]
    color_bgr: tuple[int, int, int]
    rotation: Array  # (3, 3) object -> world
    position: Array  # (3,) world


@dataclass
class RenderResult:
    """One rendered view: the image and, per object, visible and silhouette pixel counts."""

    image: NDArray[np.uint8]
    visible_pixels: dict[str, int]
    silhouette_pixels: dict[str, int]

    def visible_fraction(self, name: str) -> float:
        s = self.silhouette_pixels.get(name, 0)
        return self.visible_pixels.get(name, 0) / s if s else 0.0


# ----------------------------------------------------------------------------- meshes
def _quad(a: Array, b: Array, c: Array, d: Array, outward: Array, shade: float = 1.0) -> Face:
    v = np.array([a, b, c, d], dtype=float)
    n = np.cross(v[1] - v[0], v[2] - v[0])
    n = n / np.linalg.norm(n)
    if np.dot(n, outward) < 0.0:
        v = v[::-1]
        n = -n
    return Face(v, n, shade)


def box_faces(size: tuple[float, float, float], shade: float = 1.0) -> list[Face]:
    """Six faces of a box of extent ``size`` centred at the origin."""
    hx, hy, hz = (0.5 * s for s in size)
    faces = []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            outward = np.zeros(3)
            outward[axis] = sign
            u, w = [i for i in range(3) if i != axis]
            half = np.array([hx, hy, hz])
            corners = []
            for cu, cw in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = np.zeros(3)
                p[axis] = sign * half[axis]
                p[u] = cu * half[u]
                p[w] = cw * half[w]
                corners.append(p)
            faces.append(_quad(*corners, outward=outward, shade=shade))
    return faces


def lathe_faces(profile: list[tuple[float, float]], sides: int = 28) -> list[Face]:
    """Surface of revolution about z of a profile [(radius, z), ...] rising in z, with caps."""
    angles = np.linspace(0.0, 2.0 * math.pi, sides, endpoint=False)
    ring = np.column_stack([np.cos(angles), np.sin(angles)])
    faces = []
    for (r0, z0), (r1, z1) in itertools.pairwise(profile):
        for i in range(sides):
            j = (i + 1) % sides
            a = np.array([r0 * ring[i, 0], r0 * ring[i, 1], z0])
            b = np.array([r0 * ring[j, 0], r0 * ring[j, 1], z0])
            c = np.array([r1 * ring[j, 0], r1 * ring[j, 1], z1])
            d = np.array([r1 * ring[i, 0], r1 * ring[i, 1], z1])
            mid = 0.5 * (ring[i] + ring[j])
            outward = np.array([mid[0], mid[1], (r0 - r1) / max(z1 - z0, 1e-9)])
            faces.append(_quad(a, b, c, d, outward=outward))
    for (r, z), sign in ((profile[0], -1.0), (profile[-1], 1.0)):
        cap = np.column_stack([r * ring, np.full(sides, z)])
        if sign < 0:
            cap = cap[::-1]
        faces.append(Face(cap, np.array([0.0, 0.0, sign]), 1.0))
    return faces


def basket_faces(size: tuple[float, float, float], wall: float = 0.012) -> list[Face]:
    """Open-top container: outer walls and bottom, darker inner walls and floor, rim."""
    sx, sy, sz = size
    hx, hy, hz = 0.5 * sx, 0.5 * sy, 0.5 * sz
    ix, iy = hx - wall, hy - wall
    floor = -hz + wall
    faces = [f for f in box_faces(size) if f.normal[2] < 0.5]  # outer sides and bottom
    # Inner walls face inwards (towards the centre) and are shaded darker.
    inner = [
        ((ix, -iy), (ix, iy), np.array([-1.0, 0.0, 0.0])),
        ((-ix, iy), (-ix, -iy), np.array([1.0, 0.0, 0.0])),
        ((-ix, iy), (ix, iy), np.array([0.0, -1.0, 0.0])),
        ((ix, -iy), (-ix, -iy), np.array([0.0, 1.0, 0.0])),
    ]
    for (x0, y0), (x1, y1), n in inner:
        a = np.array([x0, y0, floor])
        b = np.array([x1, y1, floor])
        faces.append(
            _quad(a, b, np.array([x1, y1, hz]), np.array([x0, y0, hz]), outward=n, shade=0.85)
        )
    faces.append(
        _quad(np.array([-ix, -iy, floor]), np.array([ix, -iy, floor]), np.array([ix, iy, floor]),
              np.array([-ix, iy, floor]), outward=np.array([0.0, 0.0, 1.0]), shade=0.8)
    )
    # Rim: four thin top strips.
    up = np.array([0.0, 0.0, 1.0])
    for a, b, c, d in (
        ((-hx, -hy), (hx, -hy), (ix, -iy), (-ix, -iy)),
        ((hx, -hy), (hx, hy), (ix, iy), (ix, -iy)),
        ((hx, hy), (-hx, hy), (-ix, iy), (ix, iy)),
        ((-hx, hy), (-hx, -hy), (-ix, -iy), (-ix, iy)),
    ):
        faces.append(_quad(*(np.array([p[0], p[1], hz]) for p in (a, b, c, d)), outward=up))
    return faces


def object_faces(shape: str, size: tuple[float, float, float]) -> list[Face]:
    """Faces of a scenario shape (box, cylinder, basket, bottle) of extent ``size``."""
    d, h = size[0], size[2]
    r = 0.5 * d
    if shape == 'box':
        return box_faces(size)
    if shape == 'cylinder':
        return lathe_faces([(r, -0.5 * h), (r, 0.5 * h)])
    if shape == 'basket':
        return basket_faces(size)
    if shape == 'bottle':
        z0 = -bottom_below_reference('bottle', h)  # the reference point is the centroid
        return lathe_faces([(f * r, z0 + g * h) for f, g in BOTTLE_PROFILE])
    raise RenderError(f'unknown shape {shape!r} (box, cylinder, basket, bottle)')


def fill_convex(points: Array, shape: tuple[int, int]) -> NDArray[np.bool_]:
    """Grid cells (rows, cols) whose CENTRES (integer coordinates x = col, y = row) lie inside
    the convex polygon ``points`` (k, 2), as a mask of ``shape``: exact point sampling, so the
    mean of s x s such samples is the pixel's coverage (up to the sampling pattern).

    cv2.fillConvexPoly is not: it also fills every cell its outline touches, about half a cell
    outside each edge (a whole cell for a face seen edge-on), which made each object 0.5
    subpixel too fat all round (ends 0.1 px too long at 4 x 4 subpixels, area +1 %).
    """
    rows, cols = shape
    p = np.asarray(points, dtype=float)
    q = np.roll(p, -1, axis=0)
    area2 = float(np.sum(p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]))
    if rows <= 0 or cols <= 0 or abs(area2) < 1e-12:
        return np.zeros((max(rows, 0), max(cols, 0)), bool)
    # Inside: sign * cross(q - p, X - p) >= 0 for every edge, i.e. A x + B(y) >= 0 per edge.
    sign = 1.0 if area2 > 0.0 else -1.0
    e = q - p
    y = np.arange(rows, dtype=float)[:, None]
    A = -sign * e[:, 1]
    B = sign * (e[:, 0] * (y - p[:, 1]) + e[:, 1] * p[:, 0])  # (rows, edges)
    with np.errstate(divide='ignore', invalid='ignore'):
        bound = -B / A
    lower = np.where(A > 0.0, bound, -np.inf).max(axis=1)
    upper = np.where(A < 0.0, bound, np.inf).min(axis=1)
    empty = ((A == 0.0) & (B < 0.0)).any(axis=1)
    x = np.arange(cols, dtype=float)
    mask = (x >= lower[:, None]) & (x <= upper[:, None])
    mask[empty] = False
    return mask


# ----------------------------------------------------------------------------- background
@dataclass(frozen=True)
class TexturedPlane:
    """A world-fixed textured rectangle: origin, two in-plane axes with lengths, texture."""

    origin: Array
    axis_u: Array
    axis_v: Array
    length_u: float
    length_v: float
    texture: NDArray[np.uint8]

    @property
    def normal(self) -> Array:
        n = np.cross(self.axis_u, self.axis_v)
        return n / np.linalg.norm(n)


def clutter_texture(
    rng: np.random.Generator, width: int, height: int, base: tuple[int, int, int], n_items: int
) -> NDArray[np.uint8]:
    """A cluttered, non-saturated texture: shapes and lines in greys, browns and pastels.

    Saturation stays below about 70 (HSV, 0..255) so that no item looks like a toy's colour.
    """
    tex = np.empty((height, width, 3), np.uint8)
    tex[:] = base
    for _ in range(n_items):
        hue = int(rng.integers(0, 180))
        sat = int(rng.integers(0, 60))
        val = int(rng.integers(70, 230))
        colour = cv2.cvtColor(np.uint8([[[hue, sat, val]]]), cv2.COLOR_HSV2BGR)[0, 0]
        c = tuple(int(v) for v in colour)
        kind = rng.integers(0, 3)
        x, y = int(rng.integers(0, width)), int(rng.integers(0, height))
        s = int(rng.integers(width // 60 + 2, width // 10 + 4))
        if kind == 0:
            cv2.rectangle(tex, (x, y), (x + s, y + int(s * rng.uniform(0.4, 1.6))), c, -1)
        elif kind == 1:
            cv2.ellipse(tex, (x, y), (s // 2, int(s * rng.uniform(0.2, 0.6))),
                        float(rng.uniform(0, 180)), 0, 360, c, -1)
        else:
            x2, y2 = x + int(rng.integers(-3 * s, 3 * s)), y + int(rng.integers(-s, s))
            cv2.line(tex, (x, y), (x2, y2), c, int(rng.integers(2, 6)))
    noise = rng.normal(0.0, 5.0, tex.shape)
    tex = np.clip(tex.astype(float) + noise, 0, 255).astype(np.uint8)
    return cv2.GaussianBlur(tex, (0, 0), 1.2)


def default_room(rng: np.random.Generator, table_height: float = 0.75) -> list[TexturedPlane]:
    """Back wall behind the teacher, floor, and the table top the objects stand on."""
    wall = TexturedPlane(
        origin=np.array([1.6, 4.0, 0.0]), axis_u=np.array([0.0, -1.0, 0.0]),
        axis_v=np.array([0.0, 0.0, 1.0]), length_u=8.0, length_v=3.0,
        texture=clutter_texture(rng, 1600, 600, (150, 160, 165), 170),
    )
    floor = TexturedPlane(
        origin=np.array([-1.5, 4.0, 0.0]), axis_u=np.array([1.0, 0.0, 0.0]),
        axis_v=np.array([0.0, -1.0, 0.0]), length_u=3.1, length_v=8.0,
        texture=clutter_texture(rng, 400, 1000, (95, 105, 115), 30),
    )
    table = TexturedPlane(
        origin=np.array([-0.55, 0.8, table_height]), axis_u=np.array([1.0, 0.0, 0.0]),
        axis_v=np.array([0.0, -1.0, 0.0]), length_u=1.3, length_v=1.6,
        texture=clutter_texture(rng, 520, 640, (120, 150, 170), 16),
    )
    return [wall, floor, table]


# ----------------------------------------------------------------------------- renderer
class Renderer:
    """Draws scenes for one camera; caches its pixel rays, distortion map and a noise bank.

    The room is drawn by plane homographies into an ideal (undistorted) image with a margin,
    then warped through the lens distortion with ``cv2.remap``; objects are drawn directly in
    the raw image by projecting their vertices through K and D.
    """

    _MARGIN = 48
    _NOISE_BANK = 6
    _NOISE_PAD = 32

    def __init__(
        self,
        camera: PinholeCamera,
        room: list[TexturedPlane],
        noise_sigma: float = 2.0,
        blur_sigma: float = 0.6,
        seed: int = 0,
        supersample: int = 4,
    ) -> None:
        if not 1 <= int(supersample) <= 16:
            raise RenderError(f'supersample must be 1..16 subpixels per pixel side, got '
                              f'{supersample}')
        self.camera = camera
        self.supersample = int(supersample)
        self.room = room
        self.noise_sigma = float(noise_sigma)
        self.blur_sigma = float(blur_sigma)
        h, w = camera.height, camera.width
        v, u = np.mgrid[0:h, 0:w]
        xy = camera.raw_to_normalized(np.column_stack([u.ravel(), v.ravel()]).astype(float))
        # Rays (x, y, 1) in the optical frame: depth z along the optical axis scales them.
        self._rays = np.column_stack([xy, np.ones(len(xy))]).reshape(h, w, 3)
        m = self._MARGIN
        fx, fy = camera.K[0, 0], camera.K[1, 1]
        self._K_ideal = np.array(
            [[fx, 0.0, camera.K[0, 2] + m], [0.0, fy, camera.K[1, 2] + m], [0.0, 0.0, 1.0]]
        )
        self._ideal_size = (w + 2 * m, h + 2 * m)
        ideal = xy @ self._K_ideal[:2, :2].T + self._K_ideal[:2, 2]
        self._map_x = ideal[:, 0].reshape(h, w).astype(np.float32)
        self._map_y = ideal[:, 1].reshape(h, w).astype(np.float32)
        vi, ui = np.mgrid[0 : self._ideal_size[1], 0 : self._ideal_size[0]]
        self._ideal_u = ui.astype(np.float32)
        self._ideal_v = vi.astype(np.float32)
        self._shaded = []
        for plane in room:
            shade = AMBIENT + DIFFUSE * max(0.0, float(np.dot(plane.normal, LIGHT_DIRECTION)))
            tex = np.clip(plane.texture.astype(np.float32) * (0.55 + 0.45 * shade), 0, 255)
            alpha = np.full((*tex.shape[:2], 1), 255, np.uint8)
            self._shaded.append(np.concatenate([tex.astype(np.uint8), alpha], axis=2))
        bank_rng = np.random.default_rng(seed)
        pad = self._NOISE_PAD
        self._noise = [
            (bank_rng.standard_normal((h + pad, w + pad, 3), dtype=np.float32) * self.noise_sigma)
            for _ in range(self._NOISE_BANK if self.noise_sigma > 0.0 else 0)
        ]

    def render(
        self,
        objects: list[SceneObject],
        T_world_camera: Array,
        rng: np.random.Generator | None = None,
    ) -> RenderResult:
        """Image (H, W, 3) BGR of ``objects`` seen from the camera pose ``T_world_camera``."""
        cam = self.camera
        h, w = cam.height, cam.width
        T_cw = invert_transform(T_world_camera)
        R_cw, t_cw = T_cw[:3, :3], T_cw[:3, 3]
        image = self._draw_room(R_cw, t_cw, T_world_camera[:3, 3])
        silhouettes = {obj.name: 0 for obj in objects}
        visible = {obj.name: 0 for obj in objects}
        for group in self._object_groups(objects, R_cw, t_cw):
            self._draw_group(image, group, objects, R_cw, t_cw, silhouettes, visible)
        if self.blur_sigma > 0.0:
            image = cv2.GaussianBlur(image, (0, 0), self.blur_sigma)
        if self._noise and rng is not None:
            bank = self._noise[int(rng.integers(len(self._noise)))]
            dy, dx = (int(v) for v in rng.integers(0, self._NOISE_PAD, size=2))
            image += bank[dy : dy + h, dx : dx + w]
        out = np.clip(image + 0.5, 0, 255).astype(np.uint8)
        return RenderResult(out, visible, silhouettes)

    def object_coverage(self, obj: SceneObject, T_world_camera: Array) -> NDArray[np.float64]:
        """Coverage (H, W) in [0, 1] of ``obj``'s pixels as :meth:`render` draws them (its own
        object pass, no blur or noise): drawn over a black and over a white image, coverage is
        1 - (white - black). For checking the silhouettes against an exact reference."""
        T_cw = invert_transform(T_world_camera)
        R_cw, t_cw = T_cw[:3, :3], T_cw[:3, 3]
        h, w = self.camera.height, self.camera.width
        images = [np.zeros((h, w, 3), np.float32), np.ones((h, w, 3), np.float32)]
        for image in images:
            for group in self._object_groups([obj], R_cw, t_cw):
                self._draw_group(image, group, [obj], R_cw, t_cw, {}, {})
        return 1.0 - (images[1] - images[0])[..., 1].astype(float)

    # -- background planes: homographies into the ideal image, then the lens distortion
    def _draw_room(self, R_cw: Array, t_cw: Array, eye: Array) -> NDArray[np.float32]:
        size = self._ideal_size
        ideal = np.zeros((size[1], size[0], 3), np.uint8)
        K_inv_T = np.linalg.inv(self._K_ideal).T
        for plane, tex in zip(self.room, self._shaded, strict=True):
            th, tw = tex.shape[:2]
            # Texture pixel (a, b, 1) -> camera point -> ideal pixel.
            A = np.column_stack([
                R_cw @ (plane.axis_u * plane.length_u / (tw - 1)),
                R_cw @ (plane.axis_v * plane.length_v / (th - 1)),
                R_cw @ plane.origin + t_cw,
            ])
            H = self._K_ideal @ A
            if abs(np.linalg.det(H)) < 1e-12:
                continue  # the plane is seen edge-on
            warped = cv2.warpPerspective(tex, H, size, flags=cv2.INTER_LINEAR,
                                         borderMode=cv2.BORDER_CONSTANT, borderValue=0)
            mask = cv2.extractChannel(warped, 3)  # alpha: 255 inside the rectangle
            corners = np.array([[0, 0, 1], [tw - 1, 0, 1], [0, th - 1, 1], [tw - 1, th - 1, 1]])
            if ((A @ corners.T)[2] <= NEAR).any():
                # Part of the plane is behind the camera: keep only the rays that meet it in
                # front, a half-plane of the image: side * (g . (u, v, 1)) > 0.
                g = K_inv_T @ (R_cw @ plane.normal)
                g = g * float(np.dot(plane.origin - eye, plane.normal))
                facing = cv2.addWeighted(self._ideal_u, float(g[0]), self._ideal_v,
                                         float(g[1]), float(g[2]))
                _, front = cv2.threshold(facing, 0.0, 255.0, cv2.THRESH_BINARY)
                mask = cv2.bitwise_and(mask, front.astype(np.uint8))
            cv2.copyTo(cv2.cvtColor(warped, cv2.COLOR_BGRA2BGR), mask, ideal)
        raw = cv2.remap(ideal, self._map_x, self._map_y, cv2.INTER_LINEAR,
                        borderMode=cv2.BORDER_REPLICATE)
        return raw.astype(np.float32)

    # -- objects: back-face culled planar faces, depth-tested per subpixel, then box-filtered
    def _object_groups(
        self, objects: list[SceneObject], R_cw: Array, t_cw: Array
    ) -> list[tuple[list[int], tuple[int, int, int, int]]]:
        """Objects whose image boxes overlap, drawn together: (indices, pixel box x0, y0, x1,
        y1) per group; objects behind the camera or outside the image are left out."""
        cam = self.camera
        boxes: list[tuple[list[int], list[int]]] = []
        for k, obj in enumerate(objects):
            verts = np.vstack([f.vertices for f in obj.faces]) @ (R_cw @ obj.rotation).T
            verts += R_cw @ obj.position + t_cw
            verts = verts[verts[:, 2] > NEAR]
            if len(verts) == 0:
                continue
            uv = cam.project_raw(verts)
            uv = uv[np.isfinite(uv).all(axis=1)]
            if len(uv) == 0:
                continue
            x0, y0 = np.floor(uv.min(axis=0)).astype(int) - 1
            x1, y1 = np.ceil(uv.max(axis=0)).astype(int) + 2
            box = [max(x0, 0), max(y0, 0), min(x1, cam.width), min(y1, cam.height)]
            if box[0] >= box[2] or box[1] >= box[3]:
                continue
            boxes.append(([k], box))
        merged = True
        while merged:  # union of overlapping boxes until none overlap
            merged = False
            for i, j in itertools.combinations(range(len(boxes)), 2):
                a, b = boxes[i][1], boxes[j][1]
                if a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]:
                    box = [min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3])]
                    boxes[i] = (boxes[i][0] + boxes[j][0], box)
                    del boxes[j]
                    merged = True
                    break
        return [(ks, (b[0], b[1], b[2], b[3])) for ks, b in boxes]

    def _draw_group(
        self,
        image: Array,
        group: tuple[list[int], tuple[int, int, int, int]],
        objects: list[SceneObject],
        R_cw: Array,
        t_cw: Array,
        silhouettes: dict[str, int],
        visible: dict[str, int],
    ) -> None:
        """Draw a group of objects on an s x s subpixel grid of their image box (z-buffered per
        subpixel), then average each pixel's subpixels (box filter): an edge pixel gets the
        area-weighted mix of object and background, as a real sensor pixel integrates the light
        falling on it (no staircase silhouettes quantised to whole pixels)."""
        s = self.supersample
        indices, (x0, y0, x1, y1) = group
        hs, ws = s * (y1 - y0), s * (x1 - x0)
        colour = cv2.resize(image[y0:y1, x0:x1], (ws, hs), interpolation=cv2.INTER_NEAREST)
        # subpixel rays: bilinear between pixel-centre rays (cv2.resize maps subpixel centres)
        rays = cv2.resize(self._rays[y0:y1, x0:x1].astype(np.float32), (ws, hs),
                          interpolation=cv2.INTER_LINEAR)
        zbuf = np.full((hs, ws), np.inf, np.float32)
        owner = np.full((hs, ws), -1, np.int16)
        for k in indices:
            obj = objects[k]
            silhouette = np.zeros((hs, ws), bool)
            self._draw_object(colour, zbuf, owner, silhouette, rays, k, obj, R_cw, t_cw,
                              (x0, y0))
            silhouettes[obj.name] = round(int(silhouette.sum()) / (s * s))
        counts = np.bincount(owner[owner >= 0].ravel(), minlength=len(objects))
        for k in indices:
            visible[objects[k].name] = round(int(counts[k]) / (s * s))
        image[y0:y1, x0:x1] = cv2.resize(colour, (x1 - x0, y1 - y0),
                                         interpolation=cv2.INTER_AREA)

    def _draw_object(
        self,
        colour: Array,
        zbuf: Array,
        owner: NDArray[np.int16],
        silhouette: NDArray[np.bool_],
        rays: Array,
        k: int,
        obj: SceneObject,
        R_cw: Array,
        t_cw: Array,
        origin: tuple[int, int],
    ) -> None:
        """One object's faces into the subpixel buffers of a group whose box starts at pixel
        ``origin``."""
        cam = self.camera
        s = self.supersample
        hs, ws = zbuf.shape
        R_co = R_cw @ obj.rotation
        t_co = R_cw @ obj.position + t_cw
        albedo = np.array(obj.color_bgr, np.float32)
        for face in obj.faces:
            verts = face.vertices @ R_co.T + t_co
            normal = R_co @ face.normal
            if np.dot(normal, verts[0]) >= 0.0 or (verts[:, 2] <= NEAR).any():
                continue  # facing away, or crossing the near plane
            uv = cam.project_raw(verts)
            if not np.isfinite(uv).all():
                continue
            # pixel (u, v) -> subpixel coordinates of the group grid (subpixel centres at
            # integers): pixel i covers [i - 0.5, i + 0.5), i.e. subpixels s*i .. s*i + s - 1
            sub = (uv - np.asarray(origin, float) + 0.5) * s - 0.5
            a0, b0 = np.floor(sub.min(axis=0)).astype(int)
            a1, b1 = np.ceil(sub.max(axis=0)).astype(int) + 1
            a0, b0, a1, b1 = max(a0, 0), max(b0, 0), min(a1, ws), min(b1, hs)
            if a0 >= a1 or b0 >= b1:
                continue
            inside = fill_convex(sub - [a0, b0], (b1 - b0, a1 - a0))
            if not inside.any():
                continue
            silhouette[b0:b1, a0:a1] |= inside
            # Depth along the optical axis of the face plane n . X = c for each subpixel ray.
            c = float(np.dot(normal, verts[0]))
            with np.errstate(divide='ignore', invalid='ignore'):
                z = c / (rays[b0:b1, a0:a1] @ normal.astype(np.float32))
            sub_z = zbuf[b0:b1, a0:a1]
            draw = inside & (z > NEAR) & (z < sub_z)
            if not draw.any():
                continue
            world_normal = obj.rotation @ face.normal
            lambert = max(0.0, float(np.dot(world_normal, LIGHT_DIRECTION)))
            shade = face.shade * (AMBIENT + DIFFUSE * lambert)
            colour[b0:b1, a0:a1][draw] = albedo * shade
            sub_z[draw] = z[draw]
            owner[b0:b1, a0:a1][draw] = k


def render_stereo_pair(
    renderers: tuple[Renderer, Renderer],
    objects: list[SceneObject],
    camera_poses: dict[str, Array],
    rng: np.random.Generator | None = None,
    jpeg_quality: int | None = None,
) -> list[NDArray[np.uint8]]:
    """Left and right images of ``objects`` (poses ``camera_poses['camera_left'/'camera_right']``),
    each through a JPEG encode and decode at ``jpeg_quality`` if given, as the compressed
    image topics of the bags deliver them."""
    images = []
    for renderer, frame in zip(renderers, ('camera_left', 'camera_right'), strict=True):
        image = renderer.render(objects, camera_poses[frame], rng).image
        if jpeg_quality is not None:
            ok, jpeg = cv2.imencode('.jpg', image, [cv2.IMWRITE_JPEG_QUALITY, int(jpeg_quality)])
            if not ok:
                raise RenderError(f'JPEG encoding failed at quality {jpeg_quality}')
            image = cv2.imdecode(jpeg, cv2.IMREAD_COLOR)
        images.append(image)
    return images
