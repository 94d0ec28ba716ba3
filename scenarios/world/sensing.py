"""The logical sensors' inner loop: every object's centroid in both images, compiled with numba [ours, DESIGN §4].

`SensorRig.observe` runs once per control step, about 200,000 times per experiment. As numpy over surface samples
it cost about 60 us per step, mostly in the overhead of some forty small array operations; one compiled pass costs
a few microseconds, so the learning loop runs at nearly the speed of the physics (`mlrl-lab bench`).

The model is the one `cameras.py` describes:
- Perspective: an object's region is the image of its faces turned to the camera, cut at the near plane and at the
  image border, less what the ball or the opponent hides; its centroid is the region's. A flat face is measured
  exactly: its image is a polygon (`_polygon`), whose area and first moments the shoelace formula gives. A face an
  occluder may reach loses the samples it hides, each counting with its area in the image,
  f^2 * A * n.(e - p) / Z^3; a curved surface (the ball) is its samples. A region under `min_area` of the image is
  not seen.
- Omni: the mirror maps ground distance rho to image radius 0.5 * rho / (rho + rho_half) up to a range limit; a
  goal is seen by its samples, the ball and the opponent by their centres.

Fixed inputs (built once by `SensorRig`, laid out by `pack`):
- `samples`, `faces`, `face_spans`, `corners`: every object's perspective samples grouped into plane faces
  (`cameras.Faces`), each object a span of faces in `spans`; `frames` says whose frame an object's faces are in:
  `WORLD` (a goal), `BALL` or `OPPONENT` (the mover's own frame); `bounds` (K, 4) is a sphere (centre, radius)
  round each object.
- `omni`: (M, 3) the goals' ground points and areas (`OmniCamera.pack`), with `omni_spans`.
- `rig`: the float parameters, indexed by the constants below (`rig()` fills them).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from scenarios.world.cameras import OmniSpec, PerspectiveCamera
from scenarios.world.kicker import KickerSpec

WORLD, BALL, OPPONENT = 0, 1, 2
"""Frames of an object's perspective samples."""

(
    MOUNT_F,
    MOUNT_L,
    MOUNT_Z,
    SIN_PITCH,
    COS_PITCH,
    KX,
    KY,
    NEAR,
    U_MAX,
    V_MAX,
    U_NORM,
    V_NORM,
    MIN_AREA,
    RHO_HALF,
    MAX_RANGE,
    BALL_RADIUS,
    OPP_Z,
    OPP_HX,
    OPP_HY,
    OPP_HZ,
    POLAR,
    KICKER,
    CATCH_F0,
    CATCH_F1,
    CATCH_L0,
    CATCH_L1,
    CLOSED_BELOW,
    N_RIG,
) = range(28)
"""Indices into the `rig` parameter vector."""


def rig(
    camera: PerspectiveCamera,
    mirror: OmniSpec,
    ball_radius: float,
    opponent_box: tuple[float, float, float, float] | None,
    polar: bool,
    kicker: KickerSpec | None,
) -> np.ndarray:
    """The kernel's parameter vector: the cameras' constants, the ball's radius, the opponent's body box (centre
    height, half extents) as an occluder, whether each object's omni distance and bearing are read (`POLAR`), and
    the kicking device's pocket and the angle below which its paddle holds the ball."""
    out = np.zeros(N_RIG)
    out[[MOUNT_F, MOUNT_L, MOUNT_Z]] = camera.mount
    out[[SIN_PITCH, COS_PITCH, KX, KY]] = (camera.sin_pitch, camera.cos_pitch, camera.kx, camera.ky)
    out[[NEAR, U_MAX, V_MAX, MIN_AREA]] = (camera.spec.near, camera.u_max, camera.v_max, camera.min_area)
    out[[U_NORM, V_NORM]] = (math.hypot(1.0, camera.u_max), math.hypot(1.0, camera.v_max))
    out[[RHO_HALF, MAX_RANGE]] = (mirror.half_radius_distance, mirror.max_range)
    out[BALL_RADIUS] = ball_radius
    out[POLAR] = float(polar)
    if opponent_box is not None:
        out[[OPP_Z, OPP_HX, OPP_HY, OPP_HZ]] = opponent_box
    if kicker is not None:
        out[KICKER] = 1.0
        out[[CATCH_F0, CATCH_F1, CATCH_L0, CATCH_L1]] = kicker.catch_zone
        out[CLOSED_BELOW] = kicker.closed_below
    return out


FLOATS = ("samples", "faces", "corners", "bounds", "omni", "rig")
INTS = ("face_spans", "spans", "frames", "omni_spans")


def pack(arrays: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The kernel's fixed inputs, named as in `FLOATS` and `INTS`, laid end to end in one float64 and one int64
    vector (`observe` takes them so: numba unboxes each array argument apart, at about 0.1 us each). The int
    vector opens with (start, rows, columns) of every part."""
    header = 3 * (len(FLOATS) + len(INTS))
    floats, ints, table = [], [], []
    at_f, at_i = 0, header
    for name in FLOATS + INTS:
        a = np.asarray(arrays[name])
        rows, cols = a.shape[0], (a.shape[1] if a.ndim == 2 else 1)
        if name in FLOATS:
            table += [at_f, rows, cols]
            floats.append(a.astype(np.float64).ravel())
            at_f += a.size
        else:
            table += [at_i, rows, cols]
            ints.append(a.astype(np.int64).ravel())
            at_i += a.size
    return np.concatenate(floats), np.concatenate([np.array(table, dtype=np.int64), *ints])


@njit(cache=True)
def _part(buf: np.ndarray, ints: np.ndarray, k: int) -> np.ndarray:
    """Part k of `pack`'s table as a 2-D view of `buf`."""
    at, rows, cols = ints[3 * k], ints[3 * k + 1], ints[3 * k + 2]
    return buf[at : at + rows * cols].reshape((rows, cols))


@njit(cache=True)
def _sphere_hides(px: float, py: float, pz: float, c: np.ndarray, r2: float) -> bool:
    """Whether the ray from the eye to camera-frame point p passes through the sphere (centre c) before p."""
    pc = c[0] * px + c[1] * py + c[2] * pz
    pp = px * px + py * py + pz * pz
    cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2]
    return pc > 0.0 and pc < pp and cc * pp - pc * pc < r2 * pp


@njit(cache=True)
def _box_hides(px: float, py: float, pz: float, axes: np.ndarray, along: np.ndarray, half: np.ndarray) -> bool:
    """Whether the segment t * p, t in [0, 0.999), meets the oriented box (unit `axes` as rows in the camera frame,
    its centre's coordinate `along` each axis, half extents `half`): the slab test."""
    lo, hi = -math.inf, math.inf
    for k in range(3):
        d = axes[k, 0] * px + axes[k, 1] * py + axes[k, 2] * pz
        a, b = along[k] - half[k], along[k] + half[k]
        if d == 0.0:
            if a > 0.0 or b < 0.0:
                return False  # parallel to the slab and outside it
            continue
        t1, t2 = a / d, b / d
        lo = max(lo, min(t1, t2))
        hi = min(hi, max(t1, t2))
    return lo < hi and hi > 0.0 and lo < 0.999


@njit(cache=True)
def _outside_view(
    centre_x: float, centre_y: float, centre_z: float, radius: float, rot: np.ndarray, eye: np.ndarray, rig: np.ndarray
) -> bool:
    """Whether a sphere (in the frame of `eye` and `rot`) lies wholly behind the near plane or beside the view."""
    bx, by, bz = centre_x - eye[0], centre_y - eye[1], centre_z - eye[2]
    z = rot[2, 0] * bx + rot[2, 1] * by + rot[2, 2] * bz
    if z + radius <= rig[NEAR]:
        return True
    cx = abs(rot[0, 0] * bx + rot[0, 1] * by + rot[0, 2] * bz)
    cy = abs(rot[1, 0] * bx + rot[1, 1] * by + rot[1, 2] * bz)
    # Distance beyond a side plane of the view (through the eye, normal (1, 0, -u_max) / norm).
    return cx - rig[U_MAX] * z > radius * rig[U_NORM] or cy - rig[V_MAX] * z > radius * rig[V_NORM]


@njit(cache=True)
def _within_view(
    centre_x: float, centre_y: float, centre_z: float, radius: float, rot: np.ndarray, eye: np.ndarray, rig: np.ndarray
) -> bool:
    """Whether a sphere (in the frame of `eye` and `rot`) lies wholly in front of the near plane and inside the view,
    so that nothing in it needs cutting to the image."""
    bx, by, bz = centre_x - eye[0], centre_y - eye[1], centre_z - eye[2]
    z = rot[2, 0] * bx + rot[2, 1] * by + rot[2, 2] * bz
    if z - radius <= rig[NEAR]:
        return False
    cx = abs(rot[0, 0] * bx + rot[0, 1] * by + rot[0, 2] * bz)
    cy = abs(rot[1, 0] * bx + rot[1, 1] * by + rot[1, 2] * bz)
    return rig[U_MAX] * z - cx > radius * rig[U_NORM] and rig[V_MAX] * z - cy > radius * rig[V_NORM]


@njit(cache=True)
def _quad(corners: np.ndarray, rot: np.ndarray, eye: np.ndarray) -> tuple[float, float, float]:
    """`_polygon` for a face wholly in view: its four projected corners need no cutting. It sums the shoelace as it
    projects, in registers: through `_polygon`'s scratch arrays the whole kernel took 0.1 us (3%) longer."""
    area = mu = mv = 0.0
    up = vp = 0.0
    for k in range(5):
        i = 3 * (k % 4)
        dx, dy, dz = corners[i] - eye[0], corners[i + 1] - eye[1], corners[i + 2] - eye[2]
        inv = 1.0 / (rot[2, 0] * dx + rot[2, 1] * dy + rot[2, 2] * dz)
        u = (rot[0, 0] * dx + rot[0, 1] * dy + rot[0, 2] * dz) * inv
        v = (rot[1, 0] * dx + rot[1, 1] * dy + rot[1, 2] * dz) * inv
        if k > 0:
            cross = up * v - u * vp
            area += cross
            mu += (up + u) * cross
            mv += (vp + v) * cross
        up, vp = u, v
    if area < 0.0:
        area, mu, mv = -area, -mu, -mv
    return 0.5 * area, mu / 6.0, mv / 6.0


@njit(cache=True)
def _may_hide(c: np.ndarray, bx: float, by: float, bz: float, rb: float) -> bool:
    """Whether the sphere c = (centre, radius) can hide any point of the sphere (bx, by, bz, rb) from the eye at the
    origin, both in camera coordinates: their cones of sight overlap, and the first is not wholly behind."""
    rc = c[3]
    db = math.sqrt(bx * bx + by * by + bz * bz)
    dc = math.sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2])
    if db <= rb or dc <= rc:
        return True
    if dc - rc >= db + rb:
        return False
    sa, sb = rc / dc, rb / db
    cos_sum = math.sqrt(1.0 - sa * sa) * math.sqrt(1.0 - sb * sb) - sa * sb  # cos(alpha + beta) of the half-angles
    return (bx * c[0] + by * c[1] + bz * c[2]) / (db * dc) > cos_sum


@njit(cache=True)
def _clip(src: np.ndarray, n: int, dst: np.ndarray, rows: int, axis: int, sign: float, limit: float) -> int:
    """Sutherland-Hodgman: the polygon src[:rows, :n] (rows are coordinates) cut to sign * src[axis] <= limit,
    into dst; the number of vertices kept."""
    m = 0
    for i in range(n):
        j = i + 1 if i + 1 < n else 0
        di, dj = limit - sign * src[axis, i], limit - sign * src[axis, j]
        if di >= 0.0:
            for r in range(rows):
                dst[r, m] = src[r, i]
            m += 1
        if (di >= 0.0) != (dj >= 0.0):
            t = di / (di - dj)
            for r in range(rows):
                dst[r, m] = src[r, i] + t * (src[r, j] - src[r, i])
            m += 1
    return m


@njit(cache=True)
def _polygon(
    corners: np.ndarray, rot: np.ndarray, eye: np.ndarray, rig: np.ndarray, space: np.ndarray
) -> tuple[float, float, float]:
    """The image area and its first moments (in u = X/Z, v = Y/Z) of the flat face with these 12 corner
    coordinates: the face cut at the near plane, projected, and cut to the image, exactly. `space` (5, 3, 16) is
    scratch."""
    near, u_max, v_max = rig[NEAR], rig[U_MAX], rig[V_MAX]
    cam = space[0]
    inside = True
    for k in range(4):
        dx, dy, dz = corners[3 * k] - eye[0], corners[3 * k + 1] - eye[1], corners[3 * k + 2] - eye[2]
        for r in range(3):
            cam[r, k] = rot[r, 0] * dx + rot[r, 1] * dy + rot[r, 2] * dz
        inside = inside and cam[2, k] > near
    n = 4
    if not inside:
        n = _clip(cam, n, space[1], 3, 2, -1.0, -near)  # Z >= near
        cam = space[1]
    img = space[2]
    for k in range(n):
        img[0, k] = cam[0, k] / cam[2, k]
        img[1, k] = cam[1, k] / cam[2, k]
        inside = inside and abs(img[0, k]) <= u_max and abs(img[1, k]) <= v_max
    if not inside:
        a, b = space[3], space[4]
        n = _clip(img, n, a, 2, 0, 1.0, u_max)
        n = _clip(a, n, b, 2, 0, -1.0, u_max)
        n = _clip(b, n, a, 2, 1, 1.0, v_max)
        n = _clip(a, n, img, 2, 1, -1.0, v_max)
    area = mu = mv = 0.0
    for i in range(n):
        j = i + 1 if i + 1 < n else 0
        cross = img[0, i] * img[1, j] - img[0, j] * img[1, i]
        area += cross
        mu += (img[0, i] + img[0, j]) * cross
        mv += (img[1, i] + img[1, j]) * cross
    if area < 0.0:
        area, mu, mv = -area, -mu, -mv
    return 0.5 * area, mu / 6.0, mv / 6.0


@njit(cache=True)
def _persp_centroid(
    samples: np.ndarray,
    faces: np.ndarray,
    face_spans: np.ndarray,
    corners: np.ndarray,
    first: int,
    last: int,
    rot: np.ndarray,
    eye: np.ndarray,
    rig: np.ndarray,
    occ: np.ndarray,
    box_axes: np.ndarray,
    box_along: np.ndarray,
    box_half: np.ndarray,
    occluders: int,
    bound: np.ndarray,
    space: np.ndarray,
    out: np.ndarray,
) -> bool:
    """Centroid of faces [first, last) seen from `eye` with rows of `rot` (right, down, forward), both in the
    samples' frame, into out[0:2]; False when the region is too small. `occluders` bit 1: the ball, bit 2: the
    opponent's box, with `occ` (2, 4) a sphere (centre, radius) round each in camera coordinates. `bound` (x, y, z,
    radius) holds every sample and corner: when it lies wholly outside the view, no face is looked at (most steps of
    a random walk, for a goal); so for each face. A flat face is measured from its corners, less the samples an
    occluder hides where one may reach it; a curved face is its samples that show."""
    if _outside_view(bound[0], bound[1], bound[2], bound[3], rot, eye, rig):
        return False
    whole = _within_view(bound[0], bound[1], bound[2], bound[3], rot, eye, rig)
    near, u_max, v_max = rig[NEAR], rig[U_MAX], rig[V_MAX]
    f2 = rig[KX] * rig[KY]
    r2 = occ[0, 3] * occ[0, 3]
    tw = tu = tv = 0.0
    for f in range(first, last):
        facing = faces[f, 0] * eye[0] + faces[f, 1] * eye[1] + faces[f, 2] * eye[2] - faces[f, 3]  # n.(e - p)
        if facing <= 0.0:
            continue
        start, stop = face_spans[f, 0], face_spans[f, 1]
        flat = not math.isnan(corners[f, 0])
        if (
            not whole
            and (flat or stop - start > 4)
            and _outside_view(faces[f, 4], faces[f, 5], faces[f, 6], faces[f, 7], rot, eye, rig)
        ):
            continue
        reachable = False
        if flat:
            if occluders:
                dx, dy, dz = faces[f, 4] - eye[0], faces[f, 5] - eye[1], faces[f, 6] - eye[2]
                bx = rot[0, 0] * dx + rot[0, 1] * dy + rot[0, 2] * dz
                by = rot[1, 0] * dx + rot[1, 1] * dy + rot[1, 2] * dz
                bz = rot[2, 0] * dx + rot[2, 1] * dy + rot[2, 2] * dz
                reachable = (occluders & 1 and _may_hide(occ[0], bx, by, bz, faces[f, 7])) or (
                    occluders & 2 and _may_hide(occ[1], bx, by, bz, faces[f, 7])
                )
            if whole or _within_view(faces[f, 4], faces[f, 5], faces[f, 6], faces[f, 7], rot, eye, rig):
                w, wu, wv = _quad(corners[f], rot, eye)
            else:
                w, wu, wv = _polygon(corners[f], rot, eye, rig, space)
            tw += f2 * w
            tu += f2 * wu
            tv += f2 * wv
            if not reachable:
                continue
        # A curved face adds the samples that show; a flat face an occluder may reach takes away those hidden.
        sign = -1.0 if flat else 1.0
        for i in range(start, stop):
            dx, dy, dz = samples[0, i] - eye[0], samples[1, i] - eye[1], samples[2, i] - eye[2]
            z = rot[2, 0] * dx + rot[2, 1] * dy + rot[2, 2] * dz
            if z <= near:
                continue
            inv = 1.0 / z
            cx = rot[0, 0] * dx + rot[0, 1] * dy + rot[0, 2] * dz
            u = cx * inv
            if abs(u) > u_max:
                continue
            cy = rot[1, 0] * dx + rot[1, 1] * dy + rot[1, 2] * dz
            v = cy * inv
            if abs(v) > v_max:
                continue
            hidden = (occluders & 1 and _sphere_hides(cx, cy, z, occ[0], r2)) or (
                occluders & 2 and _box_hides(cx, cy, z, box_axes, box_along, box_half)
            )
            if hidden != flat:
                continue
            w = sign * samples[3, i] * facing * (inv * inv * inv)  # the image area f^2 A n.(e - p) / Z^3
            tw += w
            tu += w * u
            tv += w * v
    if tw < rig[MIN_AREA]:
        return False
    out[0] = 0.5 + rig[KX] * tu / tw
    out[1] = 0.5 + rig[KY] * tv / tw
    return True


@njit(cache=True)
def _omni_goal(
    omni: np.ndarray, start: int, stop: int, x: float, y: float, ch: float, sh: float, rig: np.ndarray, out: np.ndarray
) -> bool:
    """Area-weighted omni centroid of a goal's ground samples [start, stop) (row 2: area) within range."""
    total = fw = lw = 0.0
    for i in range(start, stop):
        dx, dy = omni[i, 0] - x, omni[i, 1] - y
        f = ch * dx + sh * dy
        le = -sh * dx + ch * dy
        rho = math.sqrt(f * f + le * le)
        if rho > rig[MAX_RANGE]:
            continue
        a = omni[i, 2]
        k = a * 0.5 / (rho + rig[RHO_HALF])
        total += a
        fw += k * f
        lw += k * le
    if total <= 0.0:
        return False
    out[0] = 0.5 - lw / total  # the robot's left is left in the image, forward is up
    out[1] = 0.5 - fw / total
    return True


@njit(cache=True)
def _omni_point(
    px: float, py: float, x: float, y: float, ch: float, sh: float, rig: np.ndarray, out: np.ndarray
) -> bool:
    """Omni image position of a ground point (the ball's or the opponent's centre)."""
    dx, dy = px - x, py - y
    rho = math.sqrt(dx * dx + dy * dy)
    if rho > rig[MAX_RANGE]:
        return False
    k = 0.5 / (rho + rig[RHO_HALF])
    out[0] = 0.5 - k * (-sh * dx + ch * dy)
    out[1] = 0.5 - k * (ch * dx + sh * dy)
    return True


@njit(cache=True)
def _into_frame(
    eye: np.ndarray, rot: np.ndarray, px: float, py: float, yaw: float, eye_l: np.ndarray, rot_l: np.ndarray
) -> None:
    """The camera's eye and rotation expressed in the frame of a body at (px, py) turned by `yaw`."""
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = eye[0] - px, eye[1] - py
    eye_l[0], eye_l[1], eye_l[2] = c * dx + s * dy, -s * dx + c * dy, eye[2]
    for r in range(3):
        rot_l[r, 0] = rot[r, 0] * c + rot[r, 1] * s
        rot_l[r, 1] = -rot[r, 0] * s + rot[r, 1] * c
        rot_l[r, 2] = rot[r, 2]


@njit(cache=True)
def _write(obs: np.ndarray, at: int, cell: np.ndarray, seen: bool) -> None:
    """[x, y, seen] at obs[at:at + 3]; unseen reads 0, 0, 0 and a seen mean is kept inside [0, 1]."""
    if seen:
        obs[at] = min(1.0, max(0.0, cell[0]))
        obs[at + 1] = min(1.0, max(0.0, cell[1]))
        obs[at + 2] = 1.0
    else:
        obs[at] = obs[at + 1] = obs[at + 2] = 0.0


@njit(cache=True)
def _polar(cell: np.ndarray, rig: np.ndarray, obs: np.ndarray, at: int, seen: bool) -> None:
    """Ground distance (m) and bearing (rad, left > 0) read back from an omni centroid, the inverse of the mirror."""
    if not seen:
        obs[at] = obs[at + 1] = 0.0
        return
    dx, dy = cell[0] - 0.5, cell[1] - 0.5
    rr = min(math.sqrt(dx * dx + dy * dy), 0.4999)
    obs[at] = min(rig[RHO_HALF] * rr / (0.5 - rr), rig[MAX_RANGE])
    obs[at + 1] = math.atan2(-dx, -dy)


@njit(cache=True)
def observe(
    floats: np.ndarray,
    ints: np.ndarray,
    x: float,
    y: float,
    heading: float,
    ball_x: float,
    ball_y: float,
    opp_x: float,
    opp_y: float,
    opp_yaw: float,
    paddle: float,
    noise: np.ndarray,
    obs: np.ndarray,
) -> None:
    """Every object's centroids into `obs`, per object [persp x, y, seen, omni x, y, seen] and, when the rig is
    `POLAR`, [omni distance, bearing]; with a `KICKER`, the paddle angle and whether the ball is held follow.

    `floats` and `ints` are the fixed inputs as `pack` lays them out. The robot's pose, the ball's place, the
    opponent's pose and the paddle angle follow; a NaN ball or opponent is not in play: not seen, and hiding
    nothing. Goals come first (one per row of `omni_spans`), then the objects `frames` marks BALL and OPPONENT.
    `noise` (K, 2, 3) per object and camera: (dx, dy) added to a seen centroid, and 0 in the last entry drops it
    (sensor dropout).
    """
    samples, faces, corners = _part(floats, ints, 0), _part(floats, ints, 1), _part(floats, ints, 2)
    bounds, omni = _part(floats, ints, 3), _part(floats, ints, 4)
    rig = _part(floats, ints, 5)[:, 0]
    face_spans, spans = _part(ints, ints, 6), _part(ints, ints, 7)
    frames = _part(ints, ints, 8)[:, 0]
    omni_spans = _part(ints, ints, 9)
    polar = rig[POLAR] > 0.0
    ch, sh = math.cos(heading), math.sin(heading)
    sp, cp = rig[SIN_PITCH], rig[COS_PITCH]
    eye = np.empty(3)
    eye[0] = x + rig[MOUNT_F] * ch - rig[MOUNT_L] * sh
    eye[1] = y + rig[MOUNT_F] * sh + rig[MOUNT_L] * ch
    eye[2] = rig[MOUNT_Z]
    rot = np.empty((3, 3))
    rot[0, 0], rot[0, 1], rot[0, 2] = sh, -ch, 0.0
    rot[1, 0], rot[1, 1], rot[1, 2] = -sp * ch, -sp * sh, -cp
    rot[2, 0], rot[2, 1], rot[2, 2] = cp * ch, cp * sh, -sp
    has_ball, has_opp = not math.isnan(ball_x), not math.isnan(opp_x)
    # The occluders in camera coordinates, when they stand in front of the camera: a sphere round each.
    occ = np.zeros((2, 4))
    r = rig[BALL_RADIUS]
    ball_occ = False
    if has_ball:
        bx, by, bz = ball_x - eye[0], ball_y - eye[1], r - eye[2]
        for k in range(3):
            occ[0, k] = rot[k, 0] * bx + rot[k, 1] * by + rot[k, 2] * bz
        occ[0, 3] = r
        ball_occ = occ[0, 2] > -r
    box_axes = np.zeros((3, 3))
    box_along = np.zeros(3)
    box_half = np.array((rig[OPP_HX], rig[OPP_HY], rig[OPP_HZ]))
    opp_occ = False
    if has_opp:
        ox, oy, oz = opp_x - eye[0], opp_y - eye[1], rig[OPP_Z] - eye[2]
        for k in range(3):
            occ[1, k] = rot[k, 0] * ox + rot[k, 1] * oy + rot[k, 2] * oz
        occ[1, 3] = math.sqrt(box_half[0] ** 2 + box_half[1] ** 2 + box_half[2] ** 2)
        opp_occ = occ[1, 2] > -0.3
        co, so = math.cos(opp_yaw), math.sin(opp_yaw)
        for a, (wx, wy, wz) in enumerate(((co, so, 0.0), (-so, co, 0.0), (0.0, 0.0, 1.0))):
            for k in range(3):
                box_axes[a, k] = rot[k, 0] * wx + rot[k, 1] * wy + rot[k, 2] * wz
            box_along[a] = box_axes[a, 0] * occ[1, 0] + box_axes[a, 1] * occ[1, 1] + box_axes[a, 2] * occ[1, 2]
    eye_l = np.empty(3)
    rot_l = np.empty((3, 3))
    cell = np.empty(2)
    space = np.empty((5, 3, 16))
    n_goals = omni_spans.shape[0]
    stride = 8 if polar else 6
    for j in range(spans.shape[0]):
        frame = frames[j]
        a, b = spans[j, 0], spans[j, 1]
        # Each object is seen in its own frame; the occluders are the other movers.
        in_play = True
        view_rot, view_eye, occ_bits = rot, eye, (1 if ball_occ else 0) | (2 if opp_occ else 0)
        if frame == BALL:
            in_play = has_ball
            _into_frame(eye, rot, ball_x, ball_y, 0.0, eye_l, rot_l)
            view_rot, view_eye, occ_bits = rot_l, eye_l, 2 if opp_occ else 0
        elif frame == OPPONENT:
            in_play = has_opp
            _into_frame(eye, rot, opp_x, opp_y, opp_yaw, eye_l, rot_l)
            view_rot, view_eye, occ_bits = rot_l, eye_l, 1 if ball_occ else 0
        seen = in_play and _persp_centroid(
            samples,
            faces,
            face_spans,
            corners,
            a,
            b,
            view_rot,
            view_eye,
            rig,
            occ,
            box_axes,
            box_along,
            box_half,
            occ_bits,
            bounds[j],
            space,
            cell,
        )
        seen = seen and noise[j, 0, 2] > 0.0
        if seen:
            cell[0] += noise[j, 0, 0]
            cell[1] += noise[j, 0, 1]
        at = j * stride
        _write(obs, at, cell, seen)
        if j < n_goals:
            seen = _omni_goal(omni, omni_spans[j, 0], omni_spans[j, 1], x, y, ch, sh, rig, cell)
        elif frame == BALL:
            seen = has_ball and _omni_point(ball_x, ball_y, x, y, ch, sh, rig, cell)
        else:
            seen = has_opp and _omni_point(opp_x, opp_y, x, y, ch, sh, rig, cell)
        seen = seen and noise[j, 1, 2] > 0.0
        if seen:
            cell[0] += noise[j, 1, 0]
            cell[1] += noise[j, 1, 1]
        _write(obs, at + 3, cell, seen)
        if polar:
            _polar(cell, rig, obs, at + 6, seen)
    if rig[KICKER] > 0.0:
        at = spans.shape[0] * stride
        obs[at] = paddle
        obs[at + 1] = 1.0 if _held(paddle, ball_x - x, ball_y - y, ch, sh, rig) else 0.0


@njit(cache=True)
def _held(paddle: float, dx: float, dy: float, ch: float, sh: float, rig: np.ndarray) -> bool:
    """Whether the paddle stands closed and the ball's centre, (dx, dy) from the robot's, lies in the pocket."""
    if math.isnan(dx) or paddle > rig[CLOSED_BELOW]:
        return False
    forward, left = ch * dx + sh * dy, -sh * dx + ch * dy
    return rig[CATCH_F0] <= forward <= rig[CATCH_F1] and rig[CATCH_L0] <= left <= rig[CATCH_L1]
