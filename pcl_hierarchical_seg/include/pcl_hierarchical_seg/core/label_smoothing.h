#pragma once
/// \file label_smoothing.h
/// \brief Boundaries placed by the evidence of a neighbourhood, not of one point.
///
/// Where two faces join tangentially (a fillet and its faces, a torus and the cylinder it
/// bends into), the two primitives lie within the noise of each other over a band about
/// sqrt(4 radius sigma) wide, and a point's own distances decide its side little better than
/// a coin: with the true primitives, the nearest-primitive labels of the generator's
/// rounded_box at 0.2 % noise score 0.654 mIoU (its fillets near 0.69 at best). This pass
/// relabels points by minimising, over the k-NN graph,
///
///   E = sum_p [ min(d_l(p)^2, (c sigma)^2) / (2 sigma^2)
///             + min(a_l(p)^2, (c tau)^2) / (2 tau^2) ]
///     + beta * #{arcs (p, q) : l_p != l_q}
///
/// (a truncated Gaussian likelihood of each point's distance d to its label's primitive and,
/// when point normals are given, of the angle a between the point's normal and the
/// primitive's there; and a Potts price on every arc across a boundary). The angle is what
/// tells the sides of a tangent join apart: the distance to the other face's primitive grows
/// as the square of the distance from the tangent line, the angle to its normal linearly
/// (rounded_box's fillets, 30k noisy points: 0.683 mIoU without the angle, 0.835 with it).
///
/// E is minimised by alpha-beta swap moves (Boykov, Veksler and Zabih, PAMI 2001): for each
/// pair of adjacent labels in turn, the exact minimum over the pair's points near their
/// common boundary, one minimum cut (Boost.Graph's Boykov-Kolmogorov max-flow). Islands of
/// the other side's label pay beta for each of their arcs and go; the boundary goes where the
/// sum of the evidence puts it. Local moves (iterated conditional modes) do much less: a
/// misplaced boundary is a local minimum of E, since moving it by one point costs arcs and
/// gains almost nothing (docs/SEGMENTATION.md).

#include <pcl_hierarchical_seg/core/neighbour_graph.h>
#include <pcl_hierarchical_seg/core/primitive.h>
#include <pcl_hierarchical_seg/core/segmentation.h>

#include <optional>
#include <vector>

namespace hps {

struct LabelSmoothingOptions
{
  /// sigma: the noise level (length units). <= 0: nothing is done.
  double noise_level = 0;
  /// Optional, by label: each segment's own RMS residual. A pair's sigma is then the larger
  /// of its two, capped by noise_level. On sparse noise-free clouds the measured noise level is
  /// the sampling's curvature, not noise (Fit4CAD's 1,500-point clouds: 1.6 % of the diagonal),
  /// and at that sigma the arcs' price outweighs exact distances: a segment whose primitive
  /// passes through its points keeps its boundary.
  std::vector<double> label_noise_levels;
  /// Optional: point normals, estimated on the cloud (sign ignored), for the angle term.
  /// They must not be the segments' own primitives' normals, which would only confirm the
  /// labels they came from.
  const std::vector<Eigen::Vector3d>* normals = nullptr;
  /// tau: the spread of those normals about the primitives' (radians); <= 0: no angle term.
  double normal_sigma = 0;
  /// The angle term counts for a pair only where its sigma (the segments' RMS) is at least
  /// this fraction of noise_level: segments fitted far more closely than the measured noise
  /// are those of sparse clean clouds, whose "noise" is their sampling, and there the
  /// normals, estimated across that sampling, are the worse evidence (Fit4CAD: 0.781 without
  /// this, 0.784 with it; PC106 0.833 -> 0.784 without).
  double angle_min_noise = 0.5;
  /// beta: the price of one graph arc between two labels, in units of the data term.
  double arc_price = 0.25;
  /// c: distances beyond c sigma count as c sigma (a point of a face the primitive does not
  /// describe is not infinitely unlikely).
  double truncation = 4.0;
  /// Sweeps over all adjacent pairs of labels, at most.
  int max_sweeps = 5;
  /// Points farther than this many graph arcs from a pair's boundary keep their labels.
  int band_hops = 1;
};

struct LabelSmoothingResult
{
  int sweeps = 0;
  std::size_t moved = 0;
};

/// Relabels in place. primitives[l] is label l's primitive (nullopt: none, every point counts
/// as at the truncation distance). kUnlabelled points neither move nor count as neighbours.
LabelSmoothingResult
smoothLabels(const PointData& data, const NeighbourGraph& graph,
             const std::vector<std::optional<Primitive>>& primitives,
             std::vector<std::uint32_t>& labels, const LabelSmoothingOptions& options);

} // namespace hps
