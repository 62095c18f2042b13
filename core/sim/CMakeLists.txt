# assimp stays inside this module (and later database).
haptoscope_module(sim DEPS haptoscope_sensor haptoscope_geometry PRIVATE_DEPS assimp::assimp)
