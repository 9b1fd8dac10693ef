# A warehouse, 30 x 20 m: two blocks of rack rows with 2.6 m aisles, a 3 m cross aisle, columns, a dock
# Made by experiments/maps/make_maps.py (ROS map_server format).
image: warehouse.png
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
