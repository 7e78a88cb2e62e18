# hps_segment configuration for noisy scans: the library defaults with twice the normal
# neighbourhood (paper section 2.1: "up to 40" for noisy data), so normals and curvatures
# average the noise out.
# Every key is optional: a key that is not given keeps its default. Use with
#   hps_segment INPUT.pcd -o OUT.pcd --config config/noisy.yaml
# Lengths marked "fraction of the diagonal" are relative to the bounding-box diagonal of the
# cloud; command-line options (--epsilon, --k-normals, ...) override these values.

# Per-point geometry (paper section 2.1).
k_graph: 10                    # neighbours of the connectivity graph U
k_normals: 40                  # neighbours for normals and curvatures (20 clean, 40 noisy)
k_normals_wide: 40             # off here: not above k_normals
normal_spread_ratio: 0.2        # dense noisy clouds: one round of spread normals per this noise-to-spacing ratio (0: off)
normal_weighting: gaussian_per_point  # uniform | gaussian_per_point | gaussian_global
splat_weights: false           # weight points by splat area (uneven sampling, section 4)
sharpen_normals: true          # keep normals from blurring across sharp edges
primitive_normal_passes: 1     # provisional segmentations whose primitives give the normals (0: off)
provisional_points: 100000     # larger clouds: the provisional segmentations on a subsample of this many (0: all)
provisional_points_clean: 30000  # the same for a clean cloud, when smaller (0: provisional_points)

# Algorithm 1: the cluster tree.
primitives: [plane, sphere, cylinder, cone, torus]  # types the clustering may use (or: all)
cost_floor: 1e-05              # unions with a relative RMS below this cost 0 (fraction of the diagonal)
lazy_updates: true             # lazy re-keying and sampled fits (false: Algorithm 1 as printed)
sample_size: 48                # points of a sampled fit (0: every point)
normal_length: 0.5             # normal term of Cost(e), in point spacings (0: the paper's cost)
superpoint_radius: 3           # superpoints as the tree's bottom level: radius in point spacings (0: off)
superpoint_normal_step: 12     # superpoints: normal step (degrees)
superpoint_size: 64            # superpoints: largest size (points)
superpoint_planes: false       # superpoints: merges inside one cost the plane's residual alone

# The cut (section 3.2).
cut: inlier_test               # inlier_test | stop_at_first_violation | skip_violating_merges | segment_count
epsilon: 0.01                  # relative RMS threshold of the two epsilon cuts
segment_count: 0               # segments of the segment_count cut
distance_factor: 4             # inlier test: distance limit in noise levels
distance_floor: 0.002          # inlier test: smallest distance limit (fraction of the diagonal)
inlier_fraction: 0.99          # inlier test: fraction of points within the distance limit
max_normal_angle: 25           # inlier test: normal angle limit (degrees)
normal_fraction: 0.9           # inlier test: fraction of normals within the angle limit
spine_search: true             # inlier test: bisect chains of small merges (false: every node top-down)
noise_level: 0                 # noise level, fraction of the diagonal (0: measured on the cloud)
merge_neighbours: true         # join adjacent segments one primitive explains
refine_first_max_noise: 0      # run Algorithm 2 before the joins too below this noise level (0: never, 1: always)
segment_cost: 20               # description-length price of a segment in nats (0: off)
min_segment_points: 20         # smaller segments dissolve into their neighbours (0: keep all)
profile_splits: true           # noisy clouds: split curved segments into the faces of their profile's straight pieces

# Algorithm 2 and the reported primitives.
refine: true                   # run Algorithm 2 on the cut segments
refinement_rounds: 4           # rounds of Algorithm 2 at most
refinement_margin: 1           # Algorithm 2: a point moves only if closer by this many segment RMS residuals
boundary_smoothing: 0.25      # noisy clouds, after Algorithm 2: price of a k-NN arc between two segments (0: off)
tangent_boundaries: true       # noisy clouds: a tangent join's boundary goes to the middle of the band the noise hides it in
geometric_polish: true         # Levenberg-Marquardt polish of each segment's primitive

threads: 0                     # OpenMP threads (0: all cores)
