# One recognition-by-parts step (all regions + part fitting) vs the whole-object BRICPSF step.
haptoscope_bench(parts_step DEPS haptoscope_parts haptoscope_engine)
