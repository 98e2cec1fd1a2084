# Parameters of nodes/map_server (map_server-compatible; the map file may also be the first argument).
map_file: ''                  # -, path: map_server YAML file to serve (nav.launch sets it; empty: first argument)
frame_id: map                 # -, frame name: frame_id of /map (non-empty)
