// Kitchen funnel: 12 cm cone on a 1.4 cm spout, 14 cm tall, 2.5 mm wall. Units: mm.
$fn = 64;
t = 2.5;
// (r, z) of the outer surface from the spout tip to the rim, then back along the inside
outer = [[7, 0], [7, 55], [60, 125], [60, 140]];
inner = [[60 - t, 140], [60 - t, 126], [7 - t, 56], [7 - t, 0]];
rotate_extrude() polygon(concat(outer, inner));
