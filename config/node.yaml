# hps_node configuration: where clouds come from, where results go, how they are segmented.
#   hps_node --config config/node.yaml [--input-dir DIR] [--output-dir DIR] [--once]
# Every key is optional; the values below are the defaults, except the two directories, which
# have none (give them here or on the command line). Relative paths are relative to the
# directory hps_node is started in. docs/APPS.md (hps_node) describes the behaviour.

input:
  source: directory          # directory | stdin (PCD clouds one after another)
  directory: scans           # the watched directory; processing/, done/, failed/ go inside it
  patterns: ["*.pcd", "*.ply", "*.xyz", "*.txt", "*.stl", "*.off"]  # file names taken (case-insensitive); hidden files never
  watch: auto                # auto (inotify, else polling) | inotify | poll
  poll_interval: 0.5         # seconds between directory scans
  settle_time: 1.0           # seconds a file must stay unchanged (size, mtime) to count as complete;
                             # a file renamed into the directory is complete at once (inotify)
  stdin_name: stdin          # source stdin: the clouds are named stdin_000001, stdin_000002, ...
  estimate_normals: false    # ignore the normals the files carry and estimate them
  mesh_points: 100000        # points sampled (uniformly by area) from an .stl or .off mesh

output:
  directory: segmented       # created if missing; must not be the input directory
  labelled_cloud: true       # NAME.labelled.pcd: x y z rgb label, one point per input point
  segments_json: true        # NAME.segments.json: every segment's primitive (written last)
  tree_json: false           # NAME.tree.json: the cluster tree (large: ~160 bytes a point)
  binary: true               # binary PCD (false: ASCII)

# The parameters of the method: any key of config/default.yaml (io/config.h), same rules.
segmentation:
  k_graph: 10
  k_normals: 20              # 40 for noisy scans
  cut: inlier_test
  threads: 0                 # OpenMP threads (0: all cores)
