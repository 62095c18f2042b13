// Padlock: 6 x 3 cm body, 5.5 cm tall, with a closed 8 mm shackle; 10 cm overall. Units: mm.
$fn = 48;
w = 60; d = 30; h = 55; corner = 8;
shackle_r = 4;        // bar radius
shackle_span = 38;    // centre to centre of the legs
union() {
  hull() for (x = [-1, 1], z = [-1, 1])
    translate([x * (w / 2 - corner), 0, h / 2 + z * (h / 2 - corner)])
      rotate([90, 0, 0]) cylinder(r = corner, h = d, center = true);
  for (x = [-1, 1]) translate([x * shackle_span / 2, 0, h - 2]) cylinder(r = shackle_r, h = 26);
  translate([0, 0, h + 24]) rotate([90, 0, 0])
    rotate_extrude(angle = 180) translate([shackle_span / 2, 0]) circle(r = shackle_r, $fn = 20);
}
