// Bowl: 15 cm across the rim, 6.5 cm deep, 4 mm wall, on a foot ring. Units: mm.
$fn = 72;
t = 4;
outer = [for (a = [0:6:90]) [30 + 45 * sin(a), 8 + 57 * (1 - cos(a))]];
profile = concat(
  [[0, 4], [26, 4], [28, 0], [34, 0], [32, 8]],
  outer,
  [for (a = [90:-6:0]) [30 + 45 * sin(a) - t * sin(a), 8 + 57 * (1 - cos(a)) + t * cos(a)]],
  [[0, 8 + t]]);
rotate_extrude() polygon(profile);
