"""Learning-based planning (PLOI, SEEK, hierarchical and random object scoring): graphs from the
IR (graphs.py, no torch), the GNN scorer and its training (model.py, torch), and the
incremental planning loop (incremental.py)."""
