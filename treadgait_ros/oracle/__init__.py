"""OpenSim 4.6 as an oracle, run in its own process and venv (.venv-opensim).

OpenSim bundles its own CasADi, which cannot share a process with the casadi wheel, so
`runner.run_opensim(...)` writes the states to a file, runs `opensim_worker.py` with
.venv-opensim's python (environment cleaned of the main venv's library paths) and reads
the results back: one process per batch of states.
"""
