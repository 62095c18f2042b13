// Wedge (door stop): 12 cm long, 6 cm wide, rising to 4.5 cm. Units: mm.
l = 120; w = 60; h = 45;
rotate([90, 0, 0]) linear_extrude(height = w, center = true) polygon([[0, 0], [l, 0], [l, h], [l - 10, h]]);
