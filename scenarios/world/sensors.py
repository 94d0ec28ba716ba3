"""The robot's logical sensors: each coloured object's centroid in the perspective and the omni image, and more.

For every object and camera the observation holds three numbers, `<obj>_<cam>_x`, `<obj>_<cam>_y` and
`<obj>_<cam>_seen`. Unseen coordinates read 0 so the vector always lies in its Box; `named()` turns them into NaN,
which is how the learning system is told "not observed" (DESIGN §3.1). Worlds with S6's variables add each
object's omni distance and bearing (`<obj>_dist`, `<obj>_bearing`), and the S5 robot its `paddle_angle` and
`ball_held`.

The objects are the goals (`goal` is the one to attack, `own_goal` the other), the `ball` and the `opponent`.
In the perspective image the ball and the opponent hide what stands behind them; optional Gaussian noise and
dropout, set per scenario, model a poorer colour tracker.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass

import numpy as np

from mlrl_core import Variable
from scenarios.world import sensing
from scenarios.world.ball import BallSpec
from scenarios.world.cameras import Faces, OmniCamera, OmniSpec, PerspectiveCamera, PerspectiveSpec
from scenarios.world.field import FieldSpec
from scenarios.world.kicker import KickerSpec
from scenarios.world.opponent import OpponentSpec
from scenarios.world.robot import RobotSpec
from scenarios.world.surfaces import bounding_sphere, box_corners, box_surfaces, spans, sphere_surfaces

CAMERAS = ("persp", "omni")
_CAMERA_DOC = {"persp": "perspective (wide-angle) image", "omni": "omni-directional image"}

Pose2D = tuple[float, float, float]


@dataclass(frozen=True)
class SensorSpec:
    """Both cameras and how densely the objects' surfaces are sampled for them."""

    perspective: PerspectiveSpec = PerspectiveSpec()
    omni: OmniSpec = OmniSpec()
    persp_spacing: float = 0.05
    """Metres between surface samples for the perspective camera."""
    omni_spacing: float = 0.15
    """Coarser samples do for the omni camera, whose image of the goal is small."""
    ball_points: int = 120
    """Surface samples on the ball for the perspective camera."""
    polar: bool = False
    """Add each object's omni distance and bearing (the S6 learner's variables)."""


Point = tuple[float, float]

_NO_POINT, _NO_POSE = (math.nan, math.nan), (math.nan, math.nan, math.nan)
"""The kernel's input for a ball or an opponent not in play: NaN, seen nowhere and hiding nothing."""


class Reading(Mapping[str, float]):
    """One observation's sensor variables by name, NaN where the object is not seen. Each is looked up when read: a
    learner reads a handful of the variables on every control step."""

    __slots__ = ("_values", "_where")

    def __init__(self, values: list[float], where: dict[str, tuple[int, int]]) -> None:
        self._values = values
        self._where = where
        """name -> (index of the value, index of its `_seen` flag or -1)."""

    def __getitem__(self, name: str) -> float:
        i, seen = self._where[name]
        values = self._values
        return values[i] if seen < 0 or values[seen] > 0.5 else math.nan

    def __iter__(self) -> Iterator[str]:
        return iter(self._where)

    def __len__(self) -> int:
        return len(self._where)

    def __repr__(self) -> str:
        return f"Reading({dict(self)!r})"


def object_names(goals: dict[str, str], ball: bool, opponent: bool) -> list[str]:
    """The sensed objects in the observation's order: the goals, then the ball and the opponent."""
    return [*goals, *(["ball"] if ball else []), *(["opponent"] if opponent else [])]


class SensorLayout:
    """What the sensors report, without computing anything: one Variable per entry of the observation vector, and
    where each named variable and its `_seen` flag lie. Cheap to build, e.g. to check a scenario's variables."""

    def __init__(self, objects: list[str], spec: SensorSpec, kicker: KickerSpec | None) -> None:
        self.spec = spec
        self.obs_variables: list[Variable] = []
        self.variables: list[Variable] = []
        """The named sensor variables (no `_seen` flags), e.g. goal_persp_x ... goal_omni_y."""
        self.where: dict[str, tuple[int, int]] = {}
        """name -> (index, index of its `_seen` flag or -1) of each sensor variable, in declaration order."""
        for name in objects:
            self._declare_object(name)
        if kicker is not None:
            lo, hi = min(kicker.angles) - 0.5, max(kicker.angles) + 0.5
            self._declare_flat(
                Variable("paddle_angle", lo, hi, "kicking device angle (rad), 0 home, < 0 catch, > 0 kick")
            )
            self._declare_flat(
                Variable("ball_held", 0.0, 1.0, "1 if the ball is in the pocket and the paddle is closed")
            )

    def _declare_object(self, name: str) -> None:
        for cam in CAMERAS:
            base = f"{name}_{cam}"
            where = f"{name}'s centroid in the {_CAMERA_DOC[cam]}"
            xv = Variable(f"{base}_x", 0.0, 1.0, f"x of the {where}, 0 = left edge, 1 = right edge")
            yv = Variable(f"{base}_y", 0.0, 1.0, f"y of the {where}, 0 = top edge, 1 = bottom edge")
            sv = Variable(f"{base}_seen", 0.0, 1.0, f"1 if the {name} is in the {_CAMERA_DOC[cam]}")
            i = len(self.obs_variables)
            self.obs_variables += [xv, yv, sv]
            self.variables += [xv, yv]
            self.where[xv.name], self.where[yv.name] = (i, i + 2), (i + 1, i + 2)
        if self.spec.polar:
            rng = self.spec.omni.max_range
            dv = Variable(f"{name}_dist", 0.0, rng, f"ground distance (m) to the {name}, read from the omni image")
            bv = Variable(
                f"{name}_bearing", -math.pi, math.pi, f"bearing (rad, left > 0) of the {name} in the omni image"
            )
            i = len(self.obs_variables)
            self.obs_variables += [dv, bv]
            self.variables += [dv, bv]
            seen = i - 1  # read from the omni image
            self.where[dv.name], self.where[bv.name] = (i, seen), (i + 1, seen)

    def _declare_flat(self, v: Variable) -> None:
        self.where[v.name] = (len(self.obs_variables), -1)
        self.obs_variables.append(v)
        self.variables.append(v)


class SensorRig:
    """Computes the observation vector from the robot's planar pose and the placement of the ball and opponent."""

    def __init__(
        self,
        field: FieldSpec,
        robot: RobotSpec,
        spec: SensorSpec,
        goals: dict[str, str],
        ball: BallSpec | None = None,
        opponent: OpponentSpec | None = None,
    ) -> None:
        """`goals` maps an object name used in variable names (e.g. "goal") to a goal of `field` (e.g. "blue")."""
        self.spec = spec
        self.perspective = PerspectiveCamera(spec.perspective, robot.persp_camera)
        self.omni = OmniCamera(spec.omni)
        names, self._packed = _pack(self.perspective, spec, field, goals, ball, opponent, robot.kicker)
        """The kernel's fixed inputs, as `sensing.pack` lays them out."""
        self._clean = np.zeros((len(names), 2, 3))
        """No noise and no dropout: the kernel's `noise` input when the sensors are perfect."""
        self._clean[:, :, 2] = 1.0
        self.noise_std = 0.0
        """Standard deviation of Gaussian noise on every seen centroid coordinate (image fractions)."""
        self.dropout = 0.0
        """Probability that a seen object reads as unseen in one camera at one step."""
        self._rng: np.random.Generator | None = None
        layout = SensorLayout(names, spec, robot.kicker)
        self.obs_variables, self.variables, self._where = layout.obs_variables, layout.variables, layout.where
        self._size = len(self.obs_variables)

    # -- reading --------------------------------------------------------------------------------------------
    def seed(self, rng: np.random.Generator | None) -> None:
        """The generator that draws sensor noise and dropout (the env passes one per episode seed)."""
        self._rng = rng

    @property
    def noise_rng(self) -> np.random.Generator | None:
        """The generator `seed` set, if any."""
        return self._rng

    def observe(
        self,
        x: float,
        y: float,
        heading: float,
        ball: Point | None = None,
        opponent: Pose2D | None = None,
        paddle: float = 0.0,
    ) -> np.ndarray:
        """The observation (float32, laid out as `obs_variables`) of a robot at (x, y, heading), with the ball at
        `ball`, the opponent at `opponent` (None: not in play, so not reported) and the paddle at `paddle` (rad)."""
        bx, by = _NO_POINT if ball is None else ball
        ox, oy, oh = _NO_POSE if opponent is None else opponent
        noise = self._clean if self._rng is None else self._noise()
        obs = np.empty(self._size, np.float32)
        sensing.observe(*self._packed, x, y, heading, bx, by, ox, oy, oh, paddle, noise, obs)
        return obs

    def _noise(self) -> np.ndarray:
        """The kernel's `noise` input for this step, drawn from the seeded generator (the clean constant while the
        noise and the dropout are both 0)."""
        assert self._rng is not None
        if self.noise_std <= 0.0 and self.dropout <= 0.0:
            return self._clean
        noise = self._clean.copy()
        if self.noise_std > 0.0:
            noise[:, :, :2] = self._rng.normal(0.0, self.noise_std, (len(noise), 2, 2))
        if self.dropout > 0.0:
            noise[:, :, 2] = self._rng.random((len(noise), 2)) >= self.dropout
        return noise

    def named(self, obs: np.ndarray) -> Reading:
        """The sensor variables of `obs` by name, NaN where the object is not seen."""
        return Reading(obs.tolist(), self._where)


def _pack(
    cam: PerspectiveCamera,
    spec: SensorSpec,
    field: FieldSpec,
    goals: dict[str, str],
    ball: BallSpec | None,
    opponent: OpponentSpec | None,
    kicker: KickerSpec | None,
) -> tuple[list[str], tuple[np.ndarray, np.ndarray]]:
    """The objects' names (`object_names`) and the kernel's fixed inputs."""
    names = object_names(goals, ball is not None, opponent is not None)
    frames = [sensing.WORLD] * len(goals)
    persp, omni = [], []
    for goal in goals.values():
        parts = field.goal_parts(field.goal(goal))
        faces = cam.pack(box_surfaces(parts, spec.persp_spacing), box_corners(parts))
        persp.append(faces.where(_facing_somewhere(faces, field, cam.mount[2])))
        omni.append(OmniCamera.pack(box_surfaces(parts, spec.omni_spacing)))
    opponent_box = None
    if ball is not None:
        frames.append(sensing.BALL)
        persp.append(cam.pack(sphere_surfaces(ball.radius, (0.0, 0.0, ball.radius), spec.ball_points)))
    if opponent is not None:
        r = opponent.robot
        body = [p for p in r.parts()["base"] if p.name == "robot_body"][0]
        lifted = type(body)(body.name, "box", body.size, body.color, (0.0, 0.0, r.base_height))
        frames.append(sensing.OPPONENT)
        persp.append(cam.pack(box_surfaces([lifted], spec.persp_spacing), box_corners([lifted])))
        opponent_box = (r.base_height, *(0.5 * d for d in r.body_size))
    faces, objects = Faces.stack(persp)
    packed = sensing.pack(
        {
            "samples": faces.samples,
            "faces": faces.faces,
            "corners": faces.corners,
            "bounds": np.array([bounding_sphere(p.points()) for p in persp]),
            "omni": np.vstack(omni) if omni else np.zeros((0, 3)),
            "rig": sensing.rig(
                cam, spec.omni, ball.radius if ball is not None else 0.0, opponent_box, spec.polar, kicker
            ),
            "face_spans": faces.spans,
            "spans": objects,
            "frames": np.array(frames, dtype=np.int64),
            "omni_spans": spans([len(o) for o in omni]),
        }
    )
    return names, packed


def _facing_somewhere(faces: Faces, field: FieldSpec, height: float) -> np.ndarray:
    """Which faces some camera position over the field (or inside a goal) can face.

    The back of a goal's back panel, for one, never faces the camera; dropping such faces makes every step cheaper.
    """
    depth = max((g.depth for g in field.goals), default=0.0)
    hx, hy = field.half_length + depth, field.half_width
    corners = np.array([(sx * hx, sy * hy, height) for sx in (-1, 1) for sy in (-1, 1)])
    # n . (c - p) is linear in c, so over a rectangle of camera positions it peaks at a corner.
    reach = (faces.faces[:, :3] @ corners.T - faces.faces[:, 3:4]).max(axis=1)
    return reach > 0.0
