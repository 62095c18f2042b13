// Chess pawn (large, 8.7 cm): base, collar and ball head. Units: mm.
$fn = 64;
head = [for (a = [-50:10:90]) [15 * cos(a), 72 + 15 * sin(a)]];
rotate_extrude()
  polygon(concat([[0, 0], [26, 0], [26, 5], [22, 9], [22, 13], [17, 17], [11, 40], [9, 52], [17, 55],
                  [17, 58], [9, 60]], head));
