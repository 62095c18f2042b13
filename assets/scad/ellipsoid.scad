// Ellipsoid: 16 x 10 x 7 cm. Units: mm.
scale([80, 50, 35]) sphere(r = 1, $fn = 64);
