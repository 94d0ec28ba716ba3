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
from dataclasses import dataclass

import numpy as np

from mlrl_core import Variable
from scenarios.world.ball import BallSpec
from scenarios.world.cameras import (
    BoxOccluder,
    Occluder,
    OmniCamera,
    OmniSpec,
    OmniTarget,
    PerspectiveCamera,
    PerspectiveSpec,
    PerspectiveTarget,
    SphereOccluder,
)
from scenarios.world.field import FieldSpec
from scenarios.world.kicker import KickerSpec
from scenarios.world.opponent import OpponentSpec
from scenarios.world.robot import RobotSpec
from scenarios.world.sighted import Landmark, Mover, mover_target, omni_polar
from scenarios.world.surfaces import Surfaces, box_surfaces, sphere_surfaces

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


@dataclass(frozen=True)
class Placement:
    """Where the world's moving things are, beyond the robot: what the sensors need of the world state."""

    ball: tuple[float, float] | None = None
    opponent: Pose2D | None = None
    """None also while the opponent is parked off the field: it is not in play, so not reported."""
    paddle: float | None = None


NO_PLACEMENT = Placement()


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
        self.kicker: KickerSpec | None = robot.kicker
        self._landmarks = [self._sight_goal(name, field, goal) for name, goal in goals.items()]
        self._landmarks_omni = OmniTarget.stack([lm.omni for lm in self._landmarks])
        """Every goal's omni samples in one target: one product per step sees them all."""
        self._ball_spec = ball
        self._ball = Mover("ball", self._ball_target(ball)) if ball is not None else None
        self._opponent_size: tuple[float, float, float] | None = None
        self._opponent = None
        if opponent is not None:
            r = opponent.robot
            self._opponent_size = (r.body_size[0], r.body_size[1], r.body_size[2])
            body = [p for p in r.parts()["base"] if p.name == "robot_body"][0]
            lifted = type(body)(body.name, "box", body.size, body.color, (0.0, 0.0, r.base_height))
            self._opponent_height = r.base_height
            self._opponent = Mover(
                "opponent", mover_target(self.perspective, box_surfaces([lifted], spec.persp_spacing))
            )
        self.noise_std = 0.0
        """Standard deviation of Gaussian noise on every seen centroid coordinate (image fractions)."""
        self.dropout = 0.0
        """Probability that a seen object reads as unseen in one camera at one step."""
        self._rng: np.random.Generator | None = None
        self.obs_variables: list[Variable] = []
        self.variables: list[Variable] = []
        self._layout: list[tuple[int, int, int, str, str]] = []
        self._polar_layout: list[tuple[int, int, int, str, str]] = []
        self._flags: list[tuple[int, str]] = []
        names = [lm.name for lm in self._landmarks] + [m.name for m in (self._ball, self._opponent) if m is not None]
        for name in names:
            self._declare_object(name)
        if self.kicker is not None:
            lo, hi = min(self.kicker.angles) - 0.5, max(self.kicker.angles) + 0.5
            self._declare_flat(
                Variable("paddle_angle", lo, hi, "kicking device angle (rad), 0 home, < 0 catch, > 0 kick")
            )
            self._declare_flat(
                Variable("ball_held", 0.0, 1.0, "1 if the ball is in the pocket and the paddle is closed")
            )

    # -- declaration ----------------------------------------------------------------------------------------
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
            self._layout.append((i, i + 1, i + 2, xv.name, yv.name))
        if self.spec.polar:
            rng = self.spec.omni.max_range
            dv = Variable(f"{name}_dist", 0.0, rng, f"ground distance (m) to the {name}, read from the omni image")
            bv = Variable(
                f"{name}_bearing", -math.pi, math.pi, f"bearing (rad, left > 0) of the {name} in the omni image"
            )
            i = len(self.obs_variables)
            self.obs_variables += [dv, bv]
            self.variables += [dv, bv]
            seen = self._layout[-1][2]
            self._polar_layout.append((i, i + 1, seen, dv.name, bv.name))

    def _declare_flat(self, v: Variable) -> None:
        self._flags.append((len(self.obs_variables), v.name))
        self.obs_variables.append(v)
        self.variables.append(v)

    def _sight_goal(self, name: str, field: FieldSpec, goal_name: str) -> Landmark:
        goal = field.goal(goal_name)
        parts = field.goal_parts(goal)
        persp = _facing_somewhere(box_surfaces(parts, self.spec.persp_spacing), field, self.perspective.mount[2])
        return Landmark(
            name,
            self.perspective.prepare(persp),
            self.omni.prepare(box_surfaces(parts, self.spec.omni_spacing)),
        )

    def _ball_target(self, ball: BallSpec) -> PerspectiveTarget:
        surfaces = sphere_surfaces(ball.radius, (0.0, 0.0, ball.radius), self.spec.ball_points)
        return mover_target(self.perspective, surfaces)

    # -- reading --------------------------------------------------------------------------------------------
    def seed(self, rng: np.random.Generator) -> None:
        """The generator that draws sensor noise and dropout (the env passes one per episode seed)."""
        self._rng = rng

    def persp_target(self, name: str) -> PerspectiveTarget:
        """The perspective camera's packed surface samples of object `name` (for tests and tools)."""
        for obj in [*self._landmarks, self._ball, self._opponent]:
            if obj is not None and obj.name == name:
                return obj.persp
        raise KeyError(f"no object {name!r}; objects: {[o.name for o in self._landmarks]}")

    def observe(self, x: float, y: float, heading: float, placement: Placement = NO_PLACEMENT) -> np.ndarray:
        """The observation (float32, laid out as `obs_variables`) of a robot at (x, y, heading)."""
        persp, omni = self.perspective, self.omni
        ball, opp = placement.ball, placement.opponent
        frame = persp.frame(x, y, heading)  # shared by every object's perspective image
        ball_occ = opp_occ = None
        if ball is not None or opp is not None:
            ball_occ, opp_occ = self._occluders(frame, placement)
        seen: list[tuple[float, float] | None] = []
        both = [o for o in (ball_occ, opp_occ) if o is not None]
        in_omni = omni.centroids(self._landmarks_omni, x, y, heading) if self._landmarks else []
        for lm, o in zip(self._landmarks, in_omni, strict=True):
            seen.append(lm.see_persp(persp, x, y, heading, both, frame))
            seen.append(o)
        if self._ball is not None:
            if ball is None:
                seen += [None, None]
            else:
                bpose = (ball[0], ball[1], 0.0)
                seen.append(self._ball.see_persp(persp, x, y, heading, bpose, [opp_occ] if opp_occ else (), frame))
                seen.append(Mover.see_omni(omni, x, y, heading, ball))
        if self._opponent is not None:
            if opp is None:
                seen += [None, None]
            else:
                occ = [ball_occ] if ball_occ else ()
                seen.append(self._opponent.see_persp(persp, x, y, heading, opp, occ, frame))
                seen.append(Mover.see_omni(omni, x, y, heading, (opp[0], opp[1])))
        if self._rng is not None and (self.noise_std > 0.0 or self.dropout > 0.0):
            seen = self._degrade(seen)
        vals: list[float] = []
        polar = self.spec.polar
        for k in range(0, len(seen), 2):
            for c in (seen[k], seen[k + 1]):
                if c is None:
                    vals += (0.0, 0.0, 0.0)
                else:
                    # Rounding can leave a mean a hair outside [0, 1]; the Box must still hold it.
                    vals += (min(1.0, max(0.0, c[0])), min(1.0, max(0.0, c[1])), 1.0)
            if polar:
                o = seen[k + 1]
                vals += omni_polar(omni, o) if o is not None else (0.0, 0.0)
        if self.kicker is not None:
            vals += self._kicker_state(x, y, heading, placement)
        return np.array(vals, dtype=np.float32)

    def _occluders(
        self, frame: tuple[np.ndarray, np.ndarray], placement: Placement
    ) -> tuple[Occluder | None, Occluder | None]:
        """The ball and the opponent as occluders in the perspective camera's `frame`, when they stand in front."""
        eye, rot = frame
        ball_occ = opp_occ = None
        if placement.ball is not None and self._ball_spec is not None:
            r = self._ball_spec.radius
            c = rot @ (np.array((placement.ball[0], placement.ball[1], r)) - eye)
            if c[2] > -r:
                ball_occ = SphereOccluder(c, r)
        if placement.opponent is not None and self._opponent_size is not None:
            ox, oy, oh = placement.opponent
            c = rot @ (np.array((ox, oy, self._opponent_height)) - eye)
            if c[2] > -0.3:
                co, so = math.cos(oh), math.sin(oh)
                axes = np.array(((co, so, 0.0), (-so, co, 0.0), (0.0, 0.0, 1.0))) @ rot.T
                opp_occ = BoxOccluder(c, axes, np.asarray(self._opponent_size) / 2)
        return ball_occ, opp_occ

    def _kicker_state(self, x: float, y: float, heading: float, placement: Placement) -> list[float]:
        assert self.kicker is not None
        angle = placement.paddle if placement.paddle is not None else 0.0
        held = 0.0
        if placement.ball is not None and self.kicker.closed(angle):
            dx, dy = placement.ball[0] - x, placement.ball[1] - y
            c, s = math.cos(heading), math.sin(heading)
            held = float(self.kicker.ball_in_pocket(c * dx + s * dy, -s * dx + c * dy))
        return [angle, held]

    def _degrade(self, seen: list[tuple[float, float] | None]) -> list[tuple[float, float] | None]:
        """Noise and dropout on the centroids, drawn from the rig's own generator."""
        assert self._rng is not None
        out: list[tuple[float, float] | None] = []
        for c in seen:
            if c is None or (self.dropout > 0.0 and self._rng.random() < self.dropout):
                out.append(None)
            elif self.noise_std > 0.0:
                n = self._rng.normal(0.0, self.noise_std, 2)
                out.append((c[0] + float(n[0]), c[1] + float(n[1])))
            else:
                out.append(c)
        return out

    def named(self, obs: np.ndarray) -> dict[str, float]:
        """The sensor variables of `obs` by name, NaN where the object is not seen."""
        vals = obs.tolist()
        out: dict[str, float] = {}
        for xi, yi, si, xn, yn in self._layout:
            if vals[si] > 0.5:
                out[xn] = vals[xi]
                out[yn] = vals[yi]
            else:
                out[xn] = math.nan
                out[yn] = math.nan
        for di, bi, si, dn, bn in self._polar_layout:
            seen = vals[si] > 0.5
            out[dn] = vals[di] if seen else math.nan
            out[bn] = vals[bi] if seen else math.nan
        for i, name in self._flags:
            out[name] = vals[i]
        if self._polar_layout or self._flags:
            out = {v.name: out[v.name] for v in self.variables}  # declaration order
        return out


def _facing_somewhere(surfaces: Surfaces, field: FieldSpec, height: float) -> Surfaces:
    """Only the points on faces that some camera position over the field (or inside a goal) can face.

    The back of a goal's back panel, for one, never faces the camera; dropping such points makes every step cheaper.
    """
    depth = max((g.depth for g in field.goals), default=0.0)
    hx, hy = field.half_length + depth, field.half_width
    corners = np.array([(sx * hx, sy * hy, height) for sx in (-1, 1) for sy in (-1, 1)])
    # n . (c - p) is linear in c, so over a rectangle of camera positions it peaks at a corner.
    reach = (surfaces.normals @ corners.T - np.einsum("ij,ij->i", surfaces.normals, surfaces.points)[:, None]).max(1)
    keep = reach > 0.0
    return Surfaces(surfaces.points[keep], surfaces.normals[keep], surfaces.areas[keep])
