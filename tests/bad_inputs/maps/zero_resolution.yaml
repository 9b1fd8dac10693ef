# A map file with a resolution of 0 (scn_map_zero_resolution.yaml); its image is never read.
image: not_an_image.pgm
resolution: 0
origin: [-1.0, -1.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
