# Simulator only: one visible person's box in the rendered image, as the ground_truth
# detector backend receives it (the truth boundary): corners and visibility, nothing
# else. No identity, no target flag, no position; the boxes of a frame come in random
# order. What the simulator knows beyond this goes to the judge only (TruthBoxArray,
# TruthPeople), on types no node of the stack subscribes to.
int32 u_min
int32 v_min
int32 u_max
int32 v_max
float32 visible_fraction      # visible pixels / pixels of the unoccluded, uncropped figure, [0, 1]
