// Feature study (thesis §4.1): cube, 5 cm side. Units: mm.
cube(50, center = true);
