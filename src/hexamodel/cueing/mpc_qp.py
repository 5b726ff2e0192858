"""The dense QP solvers the MPC can use, behind one small interface.

Each solves ``min 1/2 U'HU + g'U`` subject to ``lba <= A U <= uba`` and ``lbx <= U <= ubx``,
warm started from the previous sample's solution, and says whether it converged. They are
maintained libraries installed with the ``mpc`` extra and called on numpy arrays directly:

- ``"daqp"``: DAQP, a dual active-set method for dense QPs (Arnström, Bemporad, Axehill),
  warm started with the previous active set (and cold if that fails);
- ``"proxqp"``: ProxQP of proxsuite (dense backend), a proximal augmented-Lagrangian method,
  warm started with the previous primal and dual solution;
- ``"piqp"``: PIQP (dense), a proximal interior-point method (no warm start: interior-point
  methods do not profit from one).
"""

from __future__ import annotations

import numpy as np

#: The solvers offered, the default first.
QP_SOLVERS = ("daqp", "proxqp", "piqp")


class QpSolver:
    """``solve(H, g, A, lba, uba, lbx, ubx) -> (U or None, iterations)``; ``reset()``."""

    def __init__(self, variables: int, rows: int, max_iterations: int,
                 tolerance: float) -> None:
        self.variables, self.rows = variables, rows
        self.max_iterations, self.tolerance = max_iterations, tolerance
        self.reset()

    def reset(self) -> None:
        """Forget the warm start."""


def _import(module: str, package: str):
    try:
        return __import__(module)
    except ImportError as error:  # pragma: no cover - depends on the environment
        raise ImportError(f'the MPC\'s QP solver needs {package}: pip install "hexamodel[mpc]"'
                          ) from error


class Daqp(QpSolver):
    def __init__(self, *args) -> None:
        self._daqp = _import("daqp", "daqp")
        super().__init__(*args)

    #: DAQP's constraint flags: active, at the lower bound.
    ACTIVE, LOWER = 1, 2

    def reset(self) -> None:
        self._sense = np.zeros(self.variables + self.rows, dtype=np.int32)

    def solve(self, H, g, A, lba, uba, lbx, ubx):
        upper = np.concatenate([ubx, uba])
        lower = np.concatenate([lbx, lba])
        iterations = 0
        for _attempt in range(2):  # warm (the last active set), then cold if that failed
            x, _, flag, info = self._daqp.solve(
                H, g, A, upper, lower, self._sense.copy(), primal_tol=self.tolerance,
                iter_limit=self.max_iterations)
            iterations += int(info.get("iterations", 0))
            x = np.asarray(x)
            if flag >= 1 and np.all(np.isfinite(x)):
                lam = np.asarray(info["lam"])
                self._sense = np.where(
                    lam > 0.0, self.ACTIVE, np.where(lam < 0.0, self.ACTIVE | self.LOWER, 0)
                ).astype(np.int32)
                return x, iterations
            if not self._sense.any():
                break
            self.reset()
        self.reset()
        return None, iterations


class Proxqp(QpSolver):
    def __init__(self, *args) -> None:
        self._proxsuite = _import("proxsuite", "proxsuite")
        super().__init__(*args)

    def reset(self) -> None:
        self._qp = None

    def solve(self, H, g, A, lba, uba, lbx, ubx):
        proxqp = self._proxsuite.proxqp
        if self._qp is None:
            qp = proxqp.dense.QP(self.variables, 0, self.rows, True)
            qp.settings.eps_abs = self.tolerance
            qp.settings.max_iter = self.max_iterations
            qp.settings.verbose = False
            qp.init(H, g, None, None, A, lba, uba, lbx, ubx)
            self._qp = qp
        else:
            qp = self._qp
            qp.settings.initial_guess = proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
            qp.update(H, g, None, None, A, lba, uba, lbx, ubx)
        qp.solve()
        info = qp.results.info
        if info.status != proxqp.QPSolverOutput.PROXQP_SOLVED:
            self.reset()
            return None, int(info.iter)
        return np.array(qp.results.x), int(info.iter)


class Piqp(QpSolver):
    def __init__(self, *args) -> None:
        self._piqp = _import("piqp", "piqp")
        super().__init__(*args)

    def solve(self, H, g, A, lba, uba, lbx, ubx):
        solver = self._piqp.DenseSolver()
        solver.settings.eps_abs = self.tolerance
        solver.settings.eps_rel = 0.0
        solver.settings.max_iter = self.max_iterations
        solver.settings.verbose = False
        solver.setup(np.asfortranarray(H), g, None, None, np.asfortranarray(A), lba, uba,
                     lbx, ubx)
        status = solver.solve()
        iterations = int(solver.result.info.iter)
        if status != self._piqp.PIQP_SOLVED:
            return None, iterations
        return np.array(solver.result.x), iterations


def qp_solver(name: str, variables: int, rows: int, max_iterations: int,
              tolerance: float) -> QpSolver:
    """The solver ``name`` (one of :data:`QP_SOLVERS`) for QPs of this size."""
    kinds = {"daqp": Daqp, "proxqp": Proxqp, "piqp": Piqp}
    if name not in kinds:
        raise ValueError(f"mpc.solver must be one of {QP_SOLVERS}, got {name!r}")
    return kinds[name](variables, rows, max_iterations, tolerance)
