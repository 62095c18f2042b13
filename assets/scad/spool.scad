// Thread spool (bobbin): 6 cm flanges, 3 cm core, 8 cm tall, 1 cm bore. Units: mm.
$fn = 64;
rotate_extrude()
  polygon([[5, 0], [30, 0], [30, 6], [27, 8], [15, 10], [15, 70], [27, 72], [30, 74], [30, 80], [5, 80]]);
