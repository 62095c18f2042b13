// Beer bottle, 20 cm tall, 6 cm diameter, solid. Units: mm.
$fn = 48;
rotate_extrude()
  polygon([[0, 0], [30, 0], [30, 120], [12, 150], [12, 195], [14, 200], [0, 200]]);
