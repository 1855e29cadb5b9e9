"""An independent oracle for the equations of motion: Lagrange's equations derived with sympy.

Nothing here reads the Rust core's formulas. The model is written down as the paper's mechanical
system (Eq. (1)-(5)) in Lagrangian form:

* generalised coordinates ``q = (x1, theta1, phi1, dx1, x2, theta2, phi2, dx2)``;
* kinetic energy ``T = sum_i 1/2 M_i x_i'^2 + 1/2 B_i theta_i'^2 + 1/2 m_i (xp_i'^2 + yp_i'^2)``
  with the bob at ``xp_i = x_i + (l_i0 + dx_i) sin(phi_i)``, ``yp_i = -(l_i0 + dx_i) cos(phi_i)``;
* potential energy of the springs, of the bobs' gravity and of the repulsion ``kappa_i / r_i``
  (Eq. (4)-(5): ``kappa r / |r|^3`` is ``-grad(kappa / |r|)``), ``r_i = |(xp_i, yp_i + L_i)|``;
* Rayleigh dissipation function ``D`` of all dampers;
* belt friction of Eq. (2)-(3) as the generalised force on ``x_i`` (the blocks slide
  horizontally, so ``Q_j = F_fri,i d x_i / d q_j`` is non-zero for ``q_j = x_i`` only).

Lagrange: ``d/dt dL/dq' - dL/dq + dD/dq' = Q``, i.e. ``M(q) q'' = b(q, q')`` with the mass matrix
``M = d^2 T / dq' dq'`` and ``b = dL/dq - (d^2 L / dq' dq) q' - dD/dq' + Q``. ``M`` and the
conservative/dissipative part of ``b`` are lambdified to numpy; friction is added numerically
from the paper's Eq. (3) with ``N_i = M_i g + P_iy + Q_iy`` and the unit step ``1(N) = 0`` for
``N <= 0`` (Eq. (2)), and ``M q'' = b`` is solved with LAPACK.

Energies and powers are also provided, from the same ``T``, ``V``, ``D``, so that the energy
tests have their own formulas to compare the core's observables with.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import sympy as sp

Array = npt.NDArray[np.float64]

#: Coordinates in the project's state order (the velocities follow in the same order).
COORDS = ("x1", "theta1", "phi1", "dx1", "x2", "theta2", "phi2", "dx2")

#: Every parameter symbol the derivation uses (``L``, the oscillator distance, is not in Eq. (1)).
PARAMS = (
    "M1 M2 m1 m2 B1 B2 k c k1x k2x c1x c2x k1y k2y c1y c2y k1 k2 c1 c2 l1x l2x l1y l2y "
    "l10 l20 kp1 kp2 cp1 cp2 L1 L2 kappa1 kappa2 g"
).split()


@dataclass(frozen=True)
class LagrangianModel:
    """Lambdified pieces of the Lagrangian derivation; see the module docstring."""

    mass_matrix: Callable[..., object]
    forcing: Callable[..., object]
    energies: Callable[..., object]
    damper_power_fn: Callable[..., object]

    @staticmethod
    def _args(p: Mapping[str, float], y: Array) -> list[float]:
        return [float(p[name]) for name in PARAMS] + [float(v) for v in y]

    def normal_forces(self, p: Mapping[str, float], y: Array) -> tuple[float, float]:
        """``N_i = M_i g + P_iy + Q_iy`` from the formulas under the paper's Eq. (1)."""
        out = []
        for i, off in ((1, 0), (2, 4)):
            theta, phi, dx = y[off + 1], y[off + 2], y[off + 3]
            theta_dot, dx_dot = y[8 + off + 1], y[8 + off + 3]
            p_iy = p[f"k{i}y"] * p[f"l{i}x"] * theta + p[f"c{i}y"] * p[f"l{i}x"] * theta_dot
            q_iy = (p[f"kp{i}"] * dx + p[f"cp{i}"] * dx_dot) * math.cos(phi)
            out.append(p[f"M{i}"] * p["g"] + p_iy + q_iy)
        return out[0], out[1]

    def friction(
        self, p: Mapping[str, float], y: Array, unit_step: bool = True
    ) -> tuple[float, float]:
        """Friction forces of Eq. (3), with the unit step of Eq. (2) (``unit_step=False`` leaves
        it out: only for checking that the tests can tell the difference)."""
        forces = []
        normal = self.normal_forces(p, y)
        for i, (n, x_dot) in enumerate(zip(normal, (y[8], y[12]), strict=True), start=1):
            if unit_step and n <= 0.0:
                forces.append(0.0)
                continue
            v = p["v_dr"] - x_dot
            mu = p[f"mu{i}_st"] / (1.0 + p[f"delta{i}"] * abs(v))
            forces.append(n * math.tanh(v / p["eps"]) * mu)
        return forces[0], forces[1]

    def accelerations(self, p: Mapping[str, float], y: Array, unit_step: bool = True) -> Array:
        """``q''`` at state ``y`` (16 components, the project's layout)."""
        args = self._args(p, y)
        mass = np.array(self.mass_matrix(*args), dtype=float)
        b = np.array(self.forcing(*args), dtype=float).ravel()
        f1, f2 = self.friction(p, y, unit_step)
        b[0] += f1
        b[4] += f2
        return np.linalg.solve(mass, b)

    def rhs(self, p: Mapping[str, float], y: npt.ArrayLike, unit_step: bool = True) -> Array:
        """``dy/dt`` in the project's layout: velocities, then the accelerations."""
        y = np.asarray(y, dtype=float)
        return np.concatenate([y[8:], self.accelerations(p, y, unit_step)])

    def energy(self, p: Mapping[str, float], y: npt.ArrayLike) -> tuple[float, float]:
        """Kinetic and potential energy ``(T, V)``."""
        t, v = self.energies(*self._args(p, np.asarray(y, dtype=float)))
        return float(t), float(v)

    def damper_power(self, p: Mapping[str, float], y: npt.ArrayLike) -> float:
        """Power dissipated by the dampers, ``2 D`` (``D`` is quadratic in the velocities)."""
        return float(self.damper_power_fn(*self._args(p, np.asarray(y, dtype=float))))

    def friction_power(self, p: Mapping[str, float], y: npt.ArrayLike) -> float:
        """Power of the belt friction on the blocks, ``F_fr1 x1' + F_fr2 x2'``."""
        y = np.asarray(y, dtype=float)
        f1, f2 = self.friction(p, y)
        return f1 * y[8] + f2 * y[12]


@functools.lru_cache(maxsize=1)
def derive() -> LagrangianModel:
    """Derives the equations of motion once per process (a few seconds)."""
    par = {name: sp.Symbol(name, real=True) for name in PARAMS}
    q = [sp.Symbol(name, real=True) for name in COORDS]
    qd = [sp.Symbol(name + "_dot", real=True) for name in COORDS]

    def ddt(expr: sp.Expr) -> sp.Expr:
        """Total time derivative of a function of the coordinates only."""
        return sum((sp.diff(expr, qj) * qdj for qj, qdj in zip(q, qd, strict=True)), sp.Integer(0))

    x = {1: q[0], 2: q[4]}
    theta = {1: q[1], 2: q[5]}
    phi = {1: q[2], 2: q[6]}
    dx = {1: q[3], 2: q[7]}
    x_d = {1: qd[0], 2: qd[4]}
    theta_d = {1: qd[1], 2: qd[5]}
    dx_d = {1: qd[3], 2: qd[7]}

    kinetic = sp.Integer(0)
    potential = sp.Rational(1, 2) * par["k"] * (x[2] - x[1]) ** 2
    rayleigh = sp.Rational(1, 2) * par["c"] * (x_d[2] - x_d[1]) ** 2
    half = sp.Rational(1, 2)
    for i in (1, 2):
        rho = par[f"l{i}0"] + dx[i]
        xp = x[i] + rho * sp.sin(phi[i])
        yp = -rho * sp.cos(phi[i])
        kinetic += half * par[f"M{i}"] * x_d[i] ** 2 + half * par[f"B{i}"] * theta_d[i] ** 2
        kinetic += half * par[f"m{i}"] * (ddt(xp) ** 2 + ddt(yp) ** 2)
        # Oscillator 2 is the mirror image: its horizontal element stretches by l2y theta2 - x2.
        sign = 1 if i == 1 else -1
        s_x = par[f"l{i}y"] * theta[i] + sign * x[i]
        s_y = par[f"l{i}x"] * theta[i]
        r = sp.sqrt(xp**2 + (yp + par[f"L{i}"]) ** 2)
        potential += (
            half * par[f"k{i}x"] * s_x**2
            + half * par[f"k{i}y"] * s_y**2
            + half * par[f"k{i}"] * theta[i] ** 2
            + half * par[f"kp{i}"] * dx[i] ** 2
            + par[f"m{i}"] * par["g"] * yp
            + par[f"kappa{i}"] / r
        )
        s_x_d = par[f"l{i}y"] * theta_d[i] + sign * x_d[i]
        s_y_d = par[f"l{i}x"] * theta_d[i]
        rayleigh += (
            half * par[f"c{i}x"] * s_x_d**2
            + half * par[f"c{i}y"] * s_y_d**2
            + half * par[f"c{i}"] * theta_d[i] ** 2
            + half * par[f"cp{i}"] * dx_d[i] ** 2
        )

    lagrangian = kinetic - potential
    momenta = [sp.diff(lagrangian, v) for v in qd]
    mass = sp.Matrix(8, 8, lambda i, j: sp.diff(momenta[i], qd[j]))
    forcing = sp.Matrix(
        [
            sp.diff(lagrangian, q[i])
            - sum((sp.diff(momenta[i], q[j]) * qd[j] for j in range(8)), sp.Integer(0))
            - sp.diff(rayleigh, qd[i])
            for i in range(8)
        ]
    )
    args = [par[name] for name in PARAMS] + q + qd
    return LagrangianModel(
        mass_matrix=sp.lambdify(args, mass, modules="numpy", cse=True),
        forcing=sp.lambdify(args, forcing, modules="numpy", cse=True),
        energies=sp.lambdify(args, (kinetic, potential), modules="math", cse=True),
        damper_power_fn=sp.lambdify(args, 2 * rayleigh, modules="math", cse=True),
    )
