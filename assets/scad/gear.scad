// Spur gear: 24 teeth, module 4 (pitch diameter 9.6 cm), 2 cm thick, 2 cm bore with keyway,
// trapezoidal teeth. Units: mm.
teeth = 24; m = 4; thickness = 20; bore = 10;
pitch = m * teeth / 2; tip = pitch + m; root = pitch - 1.25 * m;
function tooth(i) = let (a = 360 / teeth, c = i * a) [
  [root * cos(c - 0.30 * a), root * sin(c - 0.30 * a)],
  [tip * cos(c - 0.14 * a), tip * sin(c - 0.14 * a)],
  [tip * cos(c + 0.14 * a), tip * sin(c + 0.14 * a)],
  [root * cos(c + 0.30 * a), root * sin(c + 0.30 * a)],
  [root * cos(c + 0.5 * a), root * sin(c + 0.5 * a)]];
linear_extrude(height = thickness)
  difference() {
    polygon([for (i = [0:teeth - 1]) each tooth(i)]);
    circle(r = bore, $fn = 48);
    translate([bore - 1, -3]) square([5, 6]);
    for (k = [0:5]) rotate(k * 60 + 30) translate([26, 0]) circle(r = 6, $fn = 32);  // lightening holes
  }
