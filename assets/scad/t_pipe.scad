// T pipe fitting: 4 cm pipe, 12 cm run, 7 cm branch, 4 mm wall, socket collars. Units: mm.
$fn = 48;
r = 20; t = 4; run = 120; branch = 70; collar = 3; collar_len = 18;
module arm(len) {  // along +z from the origin, with a collar at the end
  cylinder(r = r, h = len);
  translate([0, 0, len - collar_len]) cylinder(r = r + collar, h = collar_len);
}
difference() {
  union() {
    translate([0, 0, -run / 2]) cylinder(r = r, h = run);
    for (s = [-1, 1]) rotate([s > 0 ? 0 : 180, 0, 0]) translate([0, 0, run / 2 - collar_len])
      cylinder(r = r + collar, h = collar_len);
    rotate([-90, 0, 0]) arm(branch);
  }
  translate([0, 0, -run]) cylinder(r = r - t, h = 2 * run);
  rotate([-90, 0, 0]) cylinder(r = r - t, h = 2 * branch);
}
