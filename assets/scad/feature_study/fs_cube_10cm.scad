// Feature study (thesis §4.1): cube, 10 cm side. Units: mm.
cube(100, center = true);
