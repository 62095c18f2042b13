haptoscope_module(common)
