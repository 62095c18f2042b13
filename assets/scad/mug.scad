// Coffee mug with a D-shaped handle: 8.2 cm diameter, 9.5 cm tall, 4 mm wall. Units: mm.
$fn = 64;
radius = 41;      // outer
height = 95;
wall = 4;
bottom = 6;
handle_span = 62; // vertical distance between the handle's roots
handle_reach = 30;
grip = [6, 11];   // handle cross-section half-widths (radial, along the mug's tangent)

module body() {
  rotate_extrude()
    polygon([[0, 0], [radius - 2, 0], [radius, 2], [radius, height], [radius - wall, height],
             [radius - wall, bottom], [0, bottom]]);
}

// Half of an elliptic ring in the xz plane, outside the wall at +x, ends buried in the wall.
module handle() {
  translate([radius - 3, 0, height / 2 + 2])
    scale([handle_reach / (handle_span / 2), 1, 1])
      rotate([-90, 0, 0]) rotate([0, 0, -90])
        rotate_extrude(angle = 180, $fn = 40)
          translate([handle_span / 2, 0]) scale([grip[0], grip[1]]) circle(r = 1, $fn = 20);
}

difference() {
  union() { body(); handle(); }
  translate([0, 0, bottom]) cylinder(r = radius - wall, h = height);  // keep the handle out of the cup
}
