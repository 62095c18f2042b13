// Feature study (thesis §4.1): cylinder, radius 10 cm, height 5 cm. Units: mm.
// $fa / $fs: facets at most 3 degrees and 2 mm, so large radii stay round at a 1 cm feature radius.
cylinder(r = 100, h = 50, center = true, $fa = 3, $fs = 2);
