// Hexagonal prism: 6 cm across flats, 10 cm long. Units: mm.
cylinder(h = 100, r = 60 / 2 / cos(30), $fn = 6);
