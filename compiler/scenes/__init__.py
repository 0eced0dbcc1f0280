"""3D scene graphs: one model (model.py), its sources (a loader each) and the knowledge base."""
