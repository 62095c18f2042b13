// Hex bolt M20 x 100 with a 30 mm hex head; the thread is modelled as rings (no helix). Units: mm.
$fn = 48;
af = 30;         // head across flats
head = 13;       // head height
length = 100;    // shank below the head
pitch = 2.5;
thread_len = 50;
union() {
  translate([0, 0, length]) intersection() {
    cylinder(h = head, r = af / 2 / cos(30), $fn = 6);
    cylinder(h = head, r1 = af / 2 / cos(30) + 3, r2 = af / 2 / cos(30) - 4);  // chamfer
  }
  rotate_extrude()
    polygon(concat(
      [[0, 0], [8.2, 0]],
      [for (i = [0:thread_len / pitch - 1]) each [[10, i * pitch + pitch / 2], [8.2, (i + 1) * pitch]]],
      [[10, thread_len + 0.5], [10, length + 0.5], [0, length + 0.5]]));
}
