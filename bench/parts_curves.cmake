# Accuracy curves of recognition by parts over recorded sessions (docs/parts.md "Accuracy").
haptoscope_bench(parts_curves DEPS haptoscope_parts haptoscope_engine)
