"""Gradient-based optimisation of the attractor sequence (paper section II, [13]).

Decision variables: the task-space attractors A (M, 3H) of the H hands. A is turned into a task
path by the attractor dynamics (exactly linear) and into joint motion by the resolved-rate
whole-body controller; the scalar cost of the resulting movement is

  C = w_sim/T sum_t (y_t - mu_t)^T B_t (y_t - mu_t)            similarity, eq. 6
    + w_jl/T  sum_t sum_i phi(q_ti)                              joint limits
    + w_col/T sum_t sum_(hand, capsule) max(0, s - gap)^2        collision (capsules)
    + w_s/T   sum_t |x_(t+1) - 2 x_t + x_(t-1)|^2 / dt^4          smoothness

with y the hands' positions of the robot, x the planned task path, B_t the Task Blending Matrix
(eq. 7/8, per hand the sum of the blending of every task space it serves), phi a quadratic
penalty inside the outer (1 - band) part of each joint range and gap the distance between a hand
sphere and a capsule (other arm and body, objects not involved in that hand's task).

Gradient: analytic. The attractor-to-path map is exact (dX/dA = G); the controller is
differentiated with the tracking assumption dq_k/dx_k = J#_(k-1) (the pseudo-inverse used in the
step that reached q_k) and dy_k/dq_k = J_k; body capsules are held fixed in the collision
gradient. ``numerical_gradient`` gives central finite differences of the full rollout cost and
the tests compare the two.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import minimize

from ts_reproduction.attractor import AttractorDynamics
from ts_reproduction.control import ControllerConfig, Rollout, track
from ts_reproduction.errors import InputError
from ts_reproduction.robot import RobotModel


@dataclass(frozen=True)
class OptimisationConfig:
    """Weights of the cost terms and optimiser settings (units in the module doc)."""

    n_attractors: int = 12
    w_similarity: float = 1e4
    w_joint_limit: float = 10.0
    w_collision: float = 1e4
    w_smooth: float = 1e-7
    safety_distance: float = 0.02
    limit_band: float = 0.9
    max_iterations: int = 40
    initial_regularisation: float = 1e-6


@dataclass(frozen=True)
class Obstacle:
    """A capsule from ``a`` to ``b`` (world, m) of radius ``radius``; ``name`` of the object."""

    a: NDArray[np.float64]
    b: NDArray[np.float64]
    radius: float
    name: str


@dataclass
class HandTask:
    """Similarity target of one hand: target path (T, 3) and blending weights (T, 3)."""

    hand: int
    target: NDArray[np.float64]
    weight: NDArray[np.float64]
    involved_objects: frozenset[str] = frozenset()


@dataclass
class CostTerms:
    similarity: float
    joint_limit: float
    collision: float
    smoothness: float

    @property
    def total(self) -> float:
        return self.similarity + self.joint_limit + self.collision + self.smoothness


@dataclass
class OptimisationResult:
    """Optimised attractors, the robot's motion and the cost before and after."""

    attractors: NDArray[np.float64]
    path: NDArray[np.float64]
    rollout: Rollout
    cost: CostTerms
    initial_cost: CostTerms
    iterations: int
    evaluations: int
    seconds: float
    message: str
    endpoint_residual: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))


def _segment_closest(p: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]
                     ) -> NDArray[np.float64]:
    """Closest points on segments a-b (broadcast) to the points p (..., 3)."""
    ab = b - a
    denom = np.maximum(np.sum(ab * ab, axis=-1), 1e-12)
    s = np.clip(np.sum((p - a) * ab, axis=-1) / denom, 0.0, 1.0)
    return a + s[..., None] * ab


class TrajectoryOptimiser:
    """The reproduction problem of one scene: robot, dynamics, start posture, tasks, obstacles."""

    def __init__(self, robot: RobotModel, dynamics: AttractorDynamics, q0: NDArray[np.float64],
                 tasks: list[HandTask], obstacles: list[Obstacle] | None = None,
                 config: OptimisationConfig | None = None,
                 controller: ControllerConfig | None = None) -> None:
        if not tasks:
            raise InputError('no hand task to reproduce: the selection controls no hand')
        T = dynamics.n_steps
        for t in tasks:
            if t.target.shape != (T, 3) or t.weight.shape != (T, 3):
                raise InputError(f'hand task targets must be ({T}, 3), got {t.target.shape}')
            if not (np.all(np.isfinite(t.target)) and np.all(np.isfinite(t.weight))):
                raise InputError('hand task target or weight contains NaN')
        self.robot = robot
        self.dynamics = dynamics
        self.config = config or OptimisationConfig()
        self.controller = controller or ControllerConfig()
        self.tasks = tasks
        self.hands = [t.hand for t in tasks]
        self.obstacles = obstacles or []
        self.q0 = robot.clip(np.asarray(q0, dtype=float))
        y0, _ = robot.kinematics(self.q0, self.hands, jacobians=False)
        self.x0 = y0.reshape(-1)
        self.target = np.stack([t.target for t in tasks], axis=1)  # (T, H, 3)
        self.weight = np.stack([t.weight for t in tasks], axis=1)
        self.evaluations = 0

    # -- pieces -------------------------------------------------------------------------
    @property
    def n_hands(self) -> int:
        return len(self.tasks)

    def path(self, A: NDArray[np.float64]) -> NDArray[np.float64]:
        return self.dynamics.path(self.x0, A)

    def rollout(self, A: NDArray[np.float64]) -> Rollout:
        X = self.path(A).reshape(-1, self.n_hands, 3)
        return track(self.robot, self.q0, X, self.hands, self.dynamics.dt, self.controller)

    def initial_attractors(self) -> NDArray[np.float64]:
        """Weighted least squares of the path to the targets (the similarity term alone)."""
        G, p = self.dynamics.G, self.dynamics.p
        M = G.shape[1]
        W = self.weight.reshape(G.shape[0], -1)
        mu = self.target.reshape(G.shape[0], -1)
        A = np.empty((M, W.shape[1]))
        lam = self.config.initial_regularisation
        for d in range(W.shape[1]):
            GW = G * W[:, d:d + 1]
            lhs = G.T @ GW + lam * np.eye(M)
            rhs = GW.T @ (mu[:, d] - p * self.x0[d]) + lam * self.x0[d]
            A[:, d] = np.linalg.solve(lhs, rhs)
        return A

    def _collision(self, y: NDArray[np.float64], capsules: NDArray[np.float64]
                   ) -> tuple[float, NDArray[np.float64]]:
        """Collision penalty sum and its gradient with respect to the hand positions."""
        cfg = self.config
        robot = self.robot
        r_h = robot.config.hand_radius
        total = 0.0
        grad = np.zeros_like(y)
        T, H = y.shape[0], y.shape[1]
        obstacles_per_hand: list[list[tuple[NDArray, NDArray, float]]] = []
        for t in self.tasks:
            obs = [(o.a[None, :], o.b[None, :], o.radius) for o in self.obstacles
                   if o.name not in t.involved_objects]
            obstacles_per_hand.append(obs)
        for h, t in enumerate(self.tasks):
            arm = dict(robot.config.hand_arm_prefix).get(robot.hand_names[t.hand], '')
            a_list, b_list, r_list = [], [], []
            for a, b, r in obstacles_per_hand[h]:
                a_list.append(np.repeat(a, T, axis=0))
                b_list.append(np.repeat(b, T, axis=0))
                r_list.append(r)
            for c, (_fa, _fb, r, tag) in enumerate(robot.capsule_frames):
                if tag == arm:
                    continue
                a_list.append(capsules[:, c, 0])
                b_list.append(capsules[:, c, 1])
                r_list.append(r)
            for other in range(H):
                if other != h:
                    a_list.append(y[:, other])
                    b_list.append(y[:, other])
                    r_list.append(r_h)
            if not a_list:
                continue
            a_arr = np.stack(a_list, axis=1)  # (T, C, 3)
            b_arr = np.stack(b_list, axis=1)
            r_arr = np.asarray(r_list)[None, :]
            p = y[:, h][:, None, :]
            c = _segment_closest(p, a_arr, b_arr)
            diff = p - c
            dist = np.maximum(np.linalg.norm(diff, axis=-1), 1e-9)
            viol = np.maximum(0.0, cfg.safety_distance - (dist - r_h - r_arr))
            total += float(np.sum(viol * viol))
            grad[:, h] += np.sum((-2.0 * viol / dist)[..., None] * diff, axis=1)
        return total, grad

    def _joint_limit(self, q: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
        robot = self.robot
        mid = 0.5 * (robot.lower + robot.upper)
        half = 0.5 * (robot.upper - robot.lower)
        band = self.config.limit_band
        dev = np.abs(q - mid) - band * half
        width = (1.0 - band) * half
        viol = np.maximum(0.0, dev) / width
        grad = 2.0 * viol / width * np.sign(q - mid)
        return float(np.sum(viol * viol)), grad

    def evaluate(self, A: NDArray[np.float64], want_gradient: bool = True
                 ) -> tuple[CostTerms, NDArray[np.float64] | None, Rollout]:
        """Cost terms of the attractors A (M, 3H), the analytic gradient and the rollout."""
        cfg = self.config
        self.evaluations += 1
        X = self.path(A)  # (T, 3H)
        T = X.shape[0]
        ro = track(self.robot, self.q0, X.reshape(T, self.n_hands, 3), self.hands,
                   self.dynamics.dt, self.controller)
        err = ro.y - self.target
        c_sim = cfg.w_similarity / T * float(np.sum(self.weight * err * err))  # eq. 6
        g_y = 2.0 * cfg.w_similarity / T * self.weight * err
        jl, g_q = self._joint_limit(ro.q)
        c_jl = cfg.w_joint_limit / T * jl
        g_q = cfg.w_joint_limit / T * g_q
        col, g_col = self._collision(ro.y, ro.capsules)
        c_col = cfg.w_collision / T * col
        g_y = g_y + cfg.w_collision / T * g_col
        dt4 = self.dynamics.dt ** 4
        acc = X[2:] - 2.0 * X[1:-1] + X[:-2]
        c_s = cfg.w_smooth / T * float(np.sum(acc * acc)) / dt4
        terms = CostTerms(c_sim, c_jl, c_col, c_s)
        if not want_gradient:
            return terms, None, ro
        g_acc = 2.0 * cfg.w_smooth / T / dt4 * acc
        g_x = np.zeros_like(X)
        g_x[2:] += g_acc
        g_x[1:-1] -= 2.0 * g_acc
        g_x[:-2] += g_acc
        # controller chain rule: dC/dq_k = J_k^T g_y_k + g_q_k, dq_k/dx_k = J#_(k-1)
        g_qk = np.einsum('tdn,td->tn', ro.jac, g_y.reshape(T, -1)) + g_q
        g_x[1:] += np.einsum('tnd,tn->td', ro.pinv[:-1], g_qk[1:])
        grad = self.dynamics.G.T @ g_x
        return terms, grad, ro

    def numerical_gradient(self, A: NDArray[np.float64], eps: float = 1e-5
                           ) -> NDArray[np.float64]:
        """Central finite differences of the total cost of the full rollout."""
        grad = np.zeros_like(A)
        for idx in np.ndindex(A.shape):
            Ap = A.copy()
            Ap[idx] += eps
            Am = A.copy()
            Am[idx] -= eps
            cp = self.evaluate(Ap, want_gradient=False)[0].total
            cm = self.evaluate(Am, want_gradient=False)[0].total
            grad[idx] = (cp - cm) / (2.0 * eps)
        return grad

    def optimise(self) -> OptimisationResult:
        """L-BFGS on the attractors, started from the least-squares fit of the targets."""
        started = time.perf_counter()
        self.evaluations = 0
        A0 = self.initial_attractors()
        shape = A0.shape
        initial, _, _ = self.evaluate(A0, want_gradient=False)

        def fun(a: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
            terms, grad, _ = self.evaluate(a.reshape(shape))
            assert grad is not None
            return terms.total, grad.reshape(-1)

        res = minimize(fun, A0.reshape(-1), jac=True, method='L-BFGS-B',
                       options={'maxiter': self.config.max_iterations, 'maxcor': 20})
        A = res.x.reshape(shape)
        terms, _, ro = self.evaluate(A, want_gradient=False)
        if terms.total > initial.total:
            A = A0
            terms, _, ro = self.evaluate(A, want_gradient=False)
        residual = np.linalg.norm(ro.y[-1] - self.target[-1], axis=-1)
        return OptimisationResult(attractors=A, path=self.path(A), rollout=ro, cost=terms,
                                  initial_cost=initial, iterations=int(res.nit),
                                  evaluations=self.evaluations,
                                  seconds=time.perf_counter() - started,
                                  message=str(res.message), endpoint_residual=residual)
