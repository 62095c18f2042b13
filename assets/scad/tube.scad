// Tube (hollow cylinder): 5 cm outer, 4 cm inner diameter, 12 cm long. Units: mm.
rotate_extrude($fn = 72) translate([20, 0]) square([5, 120]);
