// Sphere, radius 5 cm. Units: mm.
sphere(r = 50, $fn = 64);
