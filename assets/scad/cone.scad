// Cone, base radius 4 cm, height 12 cm (a sharp apex and a flat base). Units: mm.
cylinder(h = 120, r1 = 40, r2 = 0, $fn = 72);
