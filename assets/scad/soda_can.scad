// Soda can (330 ml): 6.6 cm diameter, 11.5 cm tall, necked top rim and domed bottom. Units: mm.
$fn = 72;
rotate_extrude()
  polygon([[0, 10], [22, 3], [26, 0], [31, 5], [33, 12], [33, 100], [27, 110], [27, 114], [26, 115],
           [24, 112], [0, 110]]);
