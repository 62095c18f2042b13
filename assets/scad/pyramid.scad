// Square pyramid: 10 x 10 cm base, 9 cm tall. Units: mm.
b = 50; h = 90;
polyhedron(points = [[-b, -b, 0], [b, -b, 0], [b, b, 0], [-b, b, 0], [0, 0, h]],
           faces = [[0, 1, 2, 3], [0, 4, 1], [1, 4, 2], [2, 4, 3], [3, 4, 0]]);
