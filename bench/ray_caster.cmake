# Ray caster: RayCaster (Embree 3 + double refinement) vs raw Embree rtcIntersect1 on the same rays
# (the wrapper's overhead) and brute force on a small mesh. Raw Embree needs the headers here too.
haptoscope_bench(ray_caster DEPS haptoscope_sim)
target_link_libraries(bench_ray_caster PRIVATE embree)
