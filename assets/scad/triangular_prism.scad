// Triangular prism: equilateral 8 cm triangle, 12 cm long. Units: mm.
s = 80;
linear_extrude(height = 120) polygon([[-s / 2, 0], [s / 2, 0], [0, s * sqrt(3) / 2]]);
