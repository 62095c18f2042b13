// Ice-cream (sundae) glass: a tulip bowl on a short stem and a round foot, 15 cm tall,
// 10 cm across the rim, 3 mm glass; the thesis's "ice-cream glass" object. Units: mm.
$fn = 72;
t = 3;  // glass thickness
// outer profile (r, z) foot -> stem -> bowl -> rim, then the inside of the bowl back down
profile = [
  [0, 0], [38, 0], [38, 3], [30, 6], [9, 14], [6, 25], [6, 45], [12, 55], [30, 70],
  [45, 90], [50, 115], [48, 135], [50, 150],
  [50 - t, 150], [48 - t, 135], [50 - t, 115], [45 - t, 91], [30 - t, 72], [12 - t, 59], [0, 58]];
rotate_extrude() polygon(profile);
