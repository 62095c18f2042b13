// Small dumbbell: two 7 cm discs on a 3 cm knurl-free grip, 18 cm long. Units: mm.
$fn = 64;
profile = [[0, 0], [30, 0], [35, 5], [35, 35], [30, 40], [15, 45], [15, 135], [30, 140], [35, 145],
           [35, 175], [30, 180], [0, 180]];
rotate_extrude() polygon(profile);
