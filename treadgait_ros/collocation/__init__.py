"""Direct-collocation optimal control on CasADi + IPOPT (imports nothing from ROS).

    ocp = OptimalControlProblem(...)                       # problem.py: declare
    sol = solve(ocp, Method("hermite-simpson", 50), guess)  # solver.py: transcribe and solve
    sol["x"], sol.time, sol.objective, sol.status           # solution.py: results by name

Schemes: trapezoidal (order 2), hermite-simpson (4), radauN (2N-1; radau = radau3).
"""
from treadgait_ros.collocation.problem import OptimalControlProblem
from treadgait_ros.collocation.solution import Solution
from treadgait_ros.collocation.solver import (
    ConvergenceError,
    IterationInfo,
    NlpSolver,
    SolverOptions,
    require_success,
    solve,
    solve_transcription,
)
from treadgait_ros.collocation.transcription import Method, Transcription, check_intervals

__all__ = [
    "ConvergenceError", "IterationInfo", "Method", "NlpSolver", "OptimalControlProblem", "Solution",
    "SolverOptions", "Transcription", "check_intervals", "require_success", "solve",
    "solve_transcription",
]
