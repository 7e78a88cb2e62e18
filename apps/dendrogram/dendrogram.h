#pragma once
/// \file dendrogram.h
/// \brief hps_segment's --dendrogram-out: a picture of the cluster tree's upper levels, so that
/// a user sees where to cut. The last `merges` merges of Algorithm 1 are drawn as a dendrogram
/// (x: the clusters in depth-first order, y: relative RMS on a log scale), each link in the
/// colour of the segment its cluster lies in (grey across segments), the epsilon of an epsilon
/// cut as a dashed line. SVG written by hand, PNG rasterised here and encoded with VTK's PNG
/// writer (image I/O only: no rendering, so no X display is needed).
///
/// In apps/, not in the library: the library does not link VTK, and this is presentation.

#include <pcl_hierarchical_seg/core/cluster_tree.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hps_dendrogram {

/// One drawn node: an inner node among the last merges, or a cluster below them (a drawn
/// leaf, `left == right == -1`).
struct DrawnNode
{
  hps::NodeId id = hps::kNoNode;
  int left = -1, right = -1; ///< indices into Dendrogram::nodes
  double x = 0; ///< drawn leaves at 0, 1, 2, ...; an inner node between its children
  /// The node's relative RMS, at least its children's (the tree's RMS need not grow along a
  /// path; the drawing must), not below Dendrogram::y_floor.
  double y = 0;
  std::size_t size = 0;
  /// The segment holding at least 90 % of the node's points, or hps::kUnlabelled-like
  /// 0xFFFFFFFF when it spans several.
  std::uint32_t segment = 0xFFFFFFFFu;
};

struct Dendrogram
{
  std::vector<DrawnNode> nodes; ///< children before parents; the root last
  std::size_t merges = 0;       ///< inner nodes drawn
  std::size_t leaves = 0;       ///< clusters drawn (merges + 1)
  double y_floor = 1e-6;        ///< the smallest y drawn (exact data has RMS 0)
  double y_max = 1e-6;
};

/// The layout of the last `merges` merges (all of them for a smaller tree).
/// \param tree_labels the segment of every tree point (tree point order), or empty for none.
Dendrogram
layoutDendrogram(const hps::ClusterTree& tree, const std::vector<std::uint32_t>& tree_labels,
                 std::size_t merges);

struct PictureOptions
{
  int width = 1200, height = 600;
  double cut_rms = 0; ///< > 0: the epsilon of an epsilon cut, drawn as a dashed line
  std::string title;  ///< SVG only
};

/// Writes the picture, SVG or PNG by the extension of `path` (case-insensitive); throws
/// std::runtime_error ("PATH: problem") for another extension or when writing fails.
void
writeDendrogram(const std::string& path, const Dendrogram& dendrogram,
                const PictureOptions& options);

} // namespace hps_dendrogram
