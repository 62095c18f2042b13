// 90 degree pipe elbow: 4 cm pipe, 4 mm wall, 6 cm bend radius, 2 cm straight ends. Units: mm.
r = 20; t = 4; bend = 60; straight = 20;
module section() difference() { circle(r = r, $fn = 40); circle(r = r - t, $fn = 40); }
union() {
  rotate_extrude(angle = 90, $fn = 48) translate([bend, 0]) section();
  translate([bend, 0, 0]) rotate([90, 0, 0]) linear_extrude(height = straight) section();
  translate([0, bend, 0]) rotate([0, -90, 0]) rotate([0, 0, 90]) linear_extrude(height = straight) section();
}
