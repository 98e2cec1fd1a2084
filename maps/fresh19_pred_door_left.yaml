image: fresh19_pred_door_left.pgm
resolution: 0.05
origin: [-12.0, -4.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
