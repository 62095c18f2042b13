// Cuboid 10 x 6 x 4 cm (thesis experiment object "cuboid"). Units: mm.
cube([100, 60, 40], center = true);
