# Why the region filters miss the true part: registrations, feature ranks, weights per region (docs/parts.md).
haptoscope_bench(parts_diagnose DEPS haptoscope_parts haptoscope_engine)
