# Ray caster: our BVH vs brute force, and vs Embree 3 when available (Embree is linked into this
# benchmark only; core never depends on it).
haptoscope_bench(ray_caster DEPS haptoscope_sim)
find_package(embree 3 QUIET)
if(embree_FOUND)
  target_link_libraries(bench_ray_caster PRIVATE embree)
  target_compile_definitions(bench_ray_caster PRIVATE HAPTOSCOPE_HAVE_EMBREE=1)
  message(STATUS "bench_ray_caster: comparing against Embree ${embree_VERSION}")
endif()
