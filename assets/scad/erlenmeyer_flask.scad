// Erlenmeyer flask (250 ml): 8.5 cm base, 3 cm neck, 14 cm tall, 2 mm glass. Units: mm.
$fn = 64;
t = 2;
rotate_extrude()
  polygon([[0, 0], [40, 0], [42.5, 3], [42, 8], [16, 95], [15, 100], [15, 136], [17, 138], [17, 140],
           [15 - t, 140], [15 - t, 100], [16 - t, 96], [42 - t, 8], [40 - t, t], [0, t]]);
