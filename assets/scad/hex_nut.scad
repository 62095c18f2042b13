// Hex nut, 60 mm across flats, 30 mm thick, 30 mm bore. Units: mm.
$fn = 48;
difference() {
  cylinder(h = 30, r = 60 / 2 / cos(30), $fn = 6, center = true);
  cylinder(h = 32, r = 15, center = true);
}
