// Egg (goose-egg sized): 6 cm x 8.4 cm, blunt and pointed ends. Units: mm.
// Profile r(z) of an egg curve: an ellipse whose width shifts towards the blunt end.
a = 42;  // half length
b = 30;  // half width
k = 0.18;  // asymmetry
function r(t) = b * sin(t) * (1 + k * cos(t));  // t = 0 at the blunt end, 180 at the tip
rotate_extrude($fn = 64)
  polygon(concat([[0, a]], [for (t = [6:6:174]) [r(t), a * cos(t)]], [[0, -a]]));
