// L bracket (angle bracket): two 8 x 4 cm legs, 5 mm steel, two screw holes each. Units: mm.
leg = 80; width = 40; t = 5; hole = 3.5;
module plate() {
  linear_extrude(height = t)
    difference() {
      square([leg, width]);
      for (x = [40, 65]) translate([x, width / 2]) circle(r = hole, $fn = 24);
    }
}
union() {
  plate();
  translate([t, 0, 0]) rotate([0, -90, 0]) plate();
  // gusset in the corner
  translate([0, width / 2 - t / 2, 0]) rotate([90, 0, 0]) mirror([0, 0, 1])
    linear_extrude(height = t) polygon([[0, 0], [28, 0], [0, 28]]);
}
