// Screwdriver: fluted 10 cm handle (3.2 cm), 6 mm shaft, flat tip; 19 cm long. Units: mm.
$fn = 48;
flutes = 6;
module handle_section() {  // round with six grooves
  difference() {
    circle(r = 16);
    for (i = [0:flutes - 1]) rotate(i * 360 / flutes) translate([18.5, 0]) circle(r = 5, $fn = 24);
  }
}
union() {
  hull() {  // rounded butt
    translate([0, 0, 8]) linear_extrude(height = 1) handle_section();
    translate([0, 0, 2]) scale([0.8, 0.8, 1]) linear_extrude(height = 1) handle_section();
  }
  translate([0, 0, 8]) linear_extrude(height = 84) handle_section();
  translate([0, 0, 92]) cylinder(r1 = 13, r2 = 6, h = 10);   // ferrule
  translate([0, 0, 100]) cylinder(r = 3, h = 80);           // shaft
  hull() {                                                  // flat blade
    translate([0, 0, 178]) cylinder(r = 3, h = 1);
    translate([0, 0, 190]) cube([6, 0.8, 0.1], center = true);
  }
}
