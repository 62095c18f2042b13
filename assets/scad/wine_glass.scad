// Wine glass: 18.5 cm tall, bowl 8.4 cm across, 2 mm glass, thin stem, 7 cm foot. Units: mm.
$fn = 72;
t = 2;
bowl = [for (a = [12:8:124]) [40 * sin(a), 100 + 85 * (a - 12) / 112]];  // belly, then a slight taper
profile = concat(
  [[0, 0], [35, 0], [35, 2], [10, 6], [4, 14], [3.5, 90], [8, 97]],
  bowl,
  [for (i = [len(bowl) - 1:-1:0]) [bowl[i][0] - t, bowl[i][1] + (i == 0 ? 3 : 0)]],
  [[0, 103]]);
rotate_extrude() polygon(profile);
