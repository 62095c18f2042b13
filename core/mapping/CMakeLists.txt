# Fusion and free space (METHOD.md §2, thesis §3.4-3.5). OctoMap stays inside this module's .cpp
# files (DESIGN.md); the imported target's include directory is a system directory.
haptoscope_module(mapping DEPS haptoscope_session haptoscope_sensor haptoscope_geometry haptoscope_features PRIVATE_DEPS octomap)
