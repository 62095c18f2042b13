// Five-pointed star prism: 11.4 x 10.9 cm, 3 cm thick. Units: mm.
outer = 60; inner = 24; thickness = 30;
linear_extrude(height = thickness)
  polygon([for (i = [0:9]) let (r = i % 2 == 0 ? outer : inner, a = 90 + i * 36) [r * cos(a), r * sin(a)]]);
