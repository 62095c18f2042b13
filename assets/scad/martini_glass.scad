// Martini glass: conical bowl on a stem and foot, 16 cm tall. Units: mm.
$fn = 48;
rotate_extrude()
  polygon([[0, 0], [40, 0], [40, 4], [4, 8], [3, 85], [55, 160], [52, 160], [0, 92]]);
