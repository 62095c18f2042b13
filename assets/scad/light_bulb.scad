// Light bulb (A60, E27): 6 cm glass bulb, screw base modelled as rings; 10.8 cm tall. Units: mm.
$fn = 64;
centre = 78; radius = 30;
glass = [for (a = [-45:9:90]) [radius * cos(a), centre + radius * sin(a)]];
rotate_extrude()
  polygon(concat(
    [[0, 0], [6, 0], [8, 3], [12, 5]],
    [for (i = [0:5]) each [[13.5, 7 + i * 3.6], [12.5, 8.8 + i * 3.6]]],
    [[13.5, 29], [14, 32], [20, 42]],
    glass));
