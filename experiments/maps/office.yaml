# An office floor, 24 x 16 m: a corridor, eight rooms with 1.2 m doors, desks, tables, columns, an unmapped storage room (unknown cells)
# Made by experiments/maps/make_maps.py (ROS map_server format).
image: office.pgm
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
