"""Studies at scale: a grid of predictions (speeds x surfaces x model edits), one Ray task a case.

    plan = load_sweep("config/sweeps/plantarflexor_weakness.yaml")   # the whole grid checked
    store = CaseStore(out, plan)          # one folder per case, named by its content
    outcome = run_sweep(store, workers=2)  # local Ray (or address=...); resumes finished cases
    write_table(out, records); sweep_figure(rows, out / "summary.png")

Pure Python and Ray; nothing from ROS. Speeds in m/s.
"""
