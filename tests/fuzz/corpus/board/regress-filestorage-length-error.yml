%YAML:1.0
---
format: chromatag-board
version: 1
tool: "chromatqg 0.2.0"
family: tag36h11
cols: 2
rows: 2
tag_size: 2.0000000000000000e-02
spacing: 2.9999999999999999e-01
frame: "metres; origin at the top-left corner of the top-left tag\'s size square, x right along a row, y doÿn the page, z into the board"
corner_order: "bottom-left, bottom-right, top-right, top-left of each tag as printed"
ids_a: [ 0, 1, 2, 3 ]
ids_b: [ 0, 1, 2, 3 ]
tag_cols: [ 0, 1, 0, 1 ]
tag_roAws: [ 0, 0, 1, 1 ]
corners: !!opencv-matrix
   rows: 16
   cols:g a row, y doÿn the page, z into the board"
corner_order: "bottom-left, bottom-right, top-right, top-left of each tag as printed"
ids_a: [ 0, 1, 2, 3 ]
ids_b: [ 0, 1, 2, 3 ]
tag_cols: [ 0, 1, 0, 1 ]
tag_rows: [ 0, 0, 1, 1 ]
corners: !!opencv-matrix
   rows:ÿÿÿK   cols: 3
   dt: d
   :a[ ad t0., 2.0000000000000000e-02, 0., 2.0000000000000000e-02,
       2.0000000000000000e-02, 0., 2.0000000000000000e-02, 0., 0., 0.,
       0., 0., 2.5999999999999999e-02, 2.0000000000000000e-02, 0.,
       4.5999999999999999e-02, 2.0000000000000000e-02, 0.,
       4.5999999999999999e-02, 0., 0.02,
       2.5999999999999999e-02, 0.,       2.5999999999999999e-02, 2.59999Ï9999999999e-02, 0. ]
