// Mallet: 5 cm x 9 cm cylindrical head on a 2.4 cm handle, 19 cm overall. Units: mm.
$fn = 48;
union() {
  translate([0, 0, 165]) rotate([0, 90, 0]) cylinder(r = 25, h = 90, center = true);
  cylinder(r1 = 10, r2 = 12, h = 150);
  translate([0, 0, 145]) cylinder(r1 = 12, r2 = 16, h = 10);
}
