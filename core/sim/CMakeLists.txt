# assimp stays inside this module (and later database); so does Embree (ray_caster.cpp only).
haptoscope_module(sim DEPS haptoscope_sensor haptoscope_geometry PRIVATE_DEPS assimp::assimp embree)
