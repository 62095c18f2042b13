// Pitcher (jug) with a pouring spout and a handle: bellied body 11 cm across, 18 cm tall,
// 3 mm wall; the thesis's "pitcher" experiment object. Units: mm.
$fn = 64;
wall = 3;
bottom = 5;
height = 180;
// outer profile (r, z) from the foot to the rim
outer = [[40, 0], [47, 10], [54, 45], [55, 70], [51, 110], [45, 145], [44, 165], [47, 180]];
function inward(p) = [for (q = p) [q[0] - wall, q[1]]];

module solid_of(profile, z0) {
  rotate_extrude() polygon(concat([[0, z0]], profile, [[0, profile[len(profile) - 1][1]]]));
}

module spout(grow) {  // a tapered channel leaning out over the rim at +x
  hull() {
    translate([33, 0, 140 + grow]) cylinder(r = 13 - grow, h = 1);
    translate([62, 0, height + 4 + grow]) scale([1, 0.9, 1]) cylinder(r = 10 - grow, h = 1);
  }
}

module handle() {  // half an elliptic ring at -x, roots buried in the wall
  translate([-48, 0, 100])
    scale([0.9, 1, 1])
      rotate([90, 0, 0]) rotate([0, 0, 90])
        rotate_extrude(angle = 180, $fn = 40)
          translate([40, 0]) scale([7, 12]) circle(r = 1, $fn = 20);
}

difference() {
  union() { solid_of(outer, 0); spout(0); handle(); }
  translate([0, 0, bottom]) solid_of(concat(inward(outer), [[inward(outer)[len(outer) - 1][0], height + 20]]), 0);
  spout(wall);
  translate([0, 0, height + 4]) cylinder(r = 200, h = 50);  // the spout ends just above the rim
}
