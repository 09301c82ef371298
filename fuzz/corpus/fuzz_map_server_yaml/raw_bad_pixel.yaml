image: map.pgm
mode: raw
resolution: 1
origin: [0, 0, 0]
negate: 0
occupied_thresh: 0.5
free_thresh: 0.5
