// Torus ring, 13 cm outer diameter, 3 cm tube (a quoit / teething ring). Units: mm.
ring_radius = 50;  // centre of the tube
tube_radius = 15;
rotate_extrude($fn = 72) translate([ring_radius, 0]) circle(r = tube_radius, $fn = 32);
