// Cylinder, radius 3 cm, height 10 cm. Units: mm.
cylinder(h = 100, r = 30, center = true, $fn = 64);
