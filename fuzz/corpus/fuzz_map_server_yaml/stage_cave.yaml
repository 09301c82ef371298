# DERIVED by the data-gathering helper: this YAML is NOT in the source repository.
# rtv/Stage worlds/simple.world places bitmaps/cave.png (500x500 px) as a floorplan of
# size [16 16] m centred at pose [0 0 0 0]  =>  16/500 = 0.032 m/px, lower-left corner at (-8,-8).
# The image is strictly binary (0 = obstacle outline, 255 = free); thresholds are irrelevant.
# Note: Stage additionally draws a boundary around the floorplan ("boundary 1"), which is not in the PNG.
image: map.png
resolution: 0.032
origin: [-8.0, -8.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
