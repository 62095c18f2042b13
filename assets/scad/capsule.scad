// Capsule (pill): 5 cm diameter, 15 cm long, hemispherical ends. Units: mm.
r = 25; length = 150;
hull() for (z = [r, length - r]) translate([0, 0, z]) sphere(r = r, $fn = 48);
