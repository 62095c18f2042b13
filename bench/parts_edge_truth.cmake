# Which Tactile-Image edges lie on a true (mesh) edge, with per-edge image statistics (docs/parts.md, session 8).
haptoscope_bench(parts_edge_truth DEPS haptoscope_parts haptoscope_engine)
