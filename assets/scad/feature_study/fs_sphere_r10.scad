// Feature study (thesis §4.1): sphere, radius 10 cm. Units: mm.
// $fa / $fs: facets at most 3 degrees and 2 mm, so large radii stay round at a 1 cm feature radius.
sphere(r = 100, $fa = 3, $fs = 2);
