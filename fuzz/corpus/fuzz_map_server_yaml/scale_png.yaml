# scale with alpha
image: "map.png"
mode: scale
resolution: 0.1
origin: [-1.5, 2, 0.0]  # x y yaw
negate: 1
occupied_thresh: 0.9
free_thresh: 0.1
