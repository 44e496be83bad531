"""The model as the solvers see it (:mod:`~solver.kernels.solver_model`) and its numba kernels."""
