#pragma once
/// \file hierarchy_viewer.h
/// \brief hps_viewer's window: a segmented cloud coloured by segment, and a selection that
/// walks the cluster tree (paper section 6.1: click a point, turn the wheel, the selected
/// cluster grows or shrinks along the leaf-to-root path, its boundary refined on the fly).
///
/// The method stays in pcl::HierarchicalPrimitiveSegmentation: this class re-cuts through it,
/// asks it for a node's refined points (refineSelection), and draws.

#include <pcl_hierarchical_seg/hierarchical_primitive_segmentation.h>

#include <pcl/PointIndices.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

class vtkObject;
class vtkPolyData;

namespace pcl {
namespace visualization {
class PCLVisualizer;
class PointPickingEvent;
} // namespace visualization
namespace search {
template <typename PointT>
class Search;
} // namespace search
} // namespace pcl

namespace hps_viewer {

struct ViewerOptions
{
  std::string input; ///< the input's path, for the title and the saved selections
  int width = 1280;  ///< window size in pixels
  int height = 1024;
  bool offscreen = false;  ///< render for saveScreenshot() only, without showing a window
  bool text = true;        ///< the legend, the selection and the status line
  bool back_faces = false; ///< show the points facing away from the camera from the start
  double turn = 0;         ///< degrees the first view is turned about the vertical (180: back)
};

/// A segmentation read back from files (hps_segment's labelled PCD, and its SEGMENTS.json when
/// given), shown as it was saved until a cut key switches to a live cut of the recomputed
/// tree.
struct SavedSegmentation
{
  std::string source;  ///< what it was read from, for the texts ("plate_seg.pcd labels")
  std::string details; ///< where the types come from ("types from plate.json", "fitted here")
  /// Per input point: the index of its segment here, or hps::kUnlabelled.
  std::vector<std::uint32_t> labels;
  std::vector<std::uint32_t> ids;                ///< the saved label of each segment
  std::vector<pcl::RGB> colours;                 ///< each segment's saved colour
  std::vector<pcl::SegmentPrimitive> primitives; ///< type, size, relative RMS, coefficients
  std::vector<pcl::PointIndices> clusters;       ///< each segment's input indices, ascending
};

class HierarchyViewer
{
public:
  using Segmentation = pcl::HierarchicalPrimitiveSegmentation<pcl::PointXYZ>;

  /// Opens the window on a segmentation that extract() has run on.
  /// \param cloud the segmentation's input cloud.
  /// \param clusters what extract() returned (not empty).
  /// \param saved a saved segmentation to show first instead of the live cut (labels over
  ///        the same input points), or none.
  HierarchyViewer(Segmentation& segmentation, pcl::PointCloud<pcl::PointXYZ>::ConstPtr cloud,
                  std::vector<pcl::PointIndices> clusters, const ViewerOptions& options,
                  std::optional<SavedSegmentation> saved = std::nullopt);
  ~HierarchyViewer();
  HierarchyViewer(const HierarchyViewer&) = delete;
  HierarchyViewer&
  operator=(const HierarchyViewer&) = delete;

  /// Selects the leaf of an input point, as Shift+clicking it does: the highlight starts at
  /// the largest step of its path inside the point's segment. False when the point is not
  /// in the tree (not finite).
  bool
  selectPoint(pcl::index_t index);
  /// Moves the selection `steps` steps up the tree (negative: down), stopping at the ends.
  void
  walk(int steps);
  void
  clearSelection();
  /// Coarser (+1: larger epsilon or inlier tolerance, fewer segments) or finer (-1) cut.
  void
  changeCut(int direction);
  /// inlier_test -> stop_at_first_violation -> skip_violating_merges -> segment_count -> ...
  void
  nextCutMethod();
  void
  toggleShapes();
  void
  toggleNormals();
  /// Hides (default) or shows the points whose oriented normal faces away from the camera,
  /// so that the far side of a part does not show through the gaps of the near side.
  void
  toggleBackFaces();
  /// Writes the selected points (x y z, input units) to selection_<n>.pcd in the working
  /// directory, n the first free number; returns the path, or "" when nothing is selected
  /// or writing failed (with a message on stderr).
  std::string
  saveSelection();

  /// Whether the VTK key symbol is one of the viewer's keys (see pressKey()).
  static bool
  isKey(const std::string& key);
  /// Acts as the key with this VTK key symbol ("v", "bracketleft", "Prior", ...) does in
  /// the window; false for a key that is not the viewer's.
  bool
  pressKey(const std::string& key)
  {
    return handleKey(key);
  }

  /// Renders once at the window size and writes a PNG; false when no file appeared.
  bool
  saveScreenshot(const std::string& path);
  /// The interactive loop, until the window is closed or 'q' is pressed.
  void
  run();

  /// The segments shown: the saved ones until a cut key is pressed, then the live cut's.
  std::size_t
  segmentCount() const
  {
    return shownClusters().size();
  }
  /// The colour segment s is drawn in (the saved colour while the saved segmentation shows).
  pcl::RGB
  segmentColour(std::size_t s) const;
  /// Whether the saved segmentation is shown (not yet replaced by a live cut).
  bool
  showingSaved() const
  {
    return saved_ && showing_saved_;
  }
  /// The selected points, ascending input indices: the node's after the local refinement,
  /// or the node's as they are in the tree when the refinement keeps fewer than 3/4 of
  /// them (a node across several faces); empty without a selection.
  const pcl::Indices&
  selection() const
  {
    return selected_;
  }

  /// The key map of hps_viewer (what 'h' prints before PCL's).
  static void
  printKeys();

private:
  bool
  handleKey(const std::string& key);
  void
  onPick(const pcl::visualization::PointPickingEvent& event);
  /// Re-runs the cut with params_; on failure restores `previous` and says so.
  void
  recut(const hps::SegmentationParameters& previous);
  /// The selected node's refined points, and its report on stdout.
  void
  refineSelection();
  void
  updateColours();
  void
  updateShapes();
  void
  updateTexts();
  void
  addText(const std::string& text, int x, int y, int size, const double rgb[3], bool fixed);
  void
  setInitialCamera();
  /// Before each render: the cloud's vertices without the back-facing points (or all).
  static void
  onRenderStart(vtkObject* caller, unsigned long event, void* self, void* data);
  void
  cullBackFaces();
  /// The points PCL renders (one per tree point), or null.
  vtkPolyData*
  cloudData() const;
  /// The tree point under a click: of the points near the ray from the eye through the
  /// picked position (and facing the camera when back faces are hidden), the nearest to the
  /// eye. VTK's picker takes the point nearest the ray, which may lie on the far side.
  std::size_t
  frontMostPoint(const Eigen::Vector3f& picked) const;
  std::string
  cutDescription() const;
  /// The shown segmentation: saved or live (the class's last extract()).
  const std::vector<std::uint32_t>&
  shownLabels() const;
  const std::vector<pcl::SegmentPrimitive>&
  shownPrimitives() const;
  const std::vector<pcl::PointIndices>&
  shownClusters() const
  {
    return showingSaved() ? saved_->clusters : clusters_;
  }
  /// The colour of a point's label in shownLabels() (grey for unassigned points).
  pcl::RGB
  labelColour(std::uint32_t label) const;
  /// Before the first live cut replaces the saved segmentation: says so.
  void
  leaveSaved();
  /// "445 points, 441 after local refinement".
  std::string
  sizeDescription() const;

  Segmentation& segmentation_;
  pcl::PointCloud<pcl::PointXYZ>::ConstPtr cloud_;
  ViewerOptions options_;
  hps::SegmentationParameters params_;
  std::vector<pcl::PointIndices> clusters_; ///< the live cut's
  std::optional<SavedSegmentation> saved_;
  bool showing_saved_ = true; ///< with saved_: until a cut key is pressed

  std::shared_ptr<pcl::visualization::PCLVisualizer> viewer_;
  pcl::PointCloud<pcl::PointXYZ>::Ptr tree_points_; ///< the valid points, in tree order
  pcl::PointCloud<pcl::PointXYZRGB>::Ptr display_;  ///< the same, coloured
  std::shared_ptr<pcl::search::Search<pcl::PointXYZ>> search_; ///< over tree_points_

  // The selection: the clicked point, its walk and where on it we are.
  pcl::index_t picked_ = -1;
  std::vector<hps::NodeId> steps_;
  std::size_t step_ = 0;
  pcl::Indices selected_; ///< the node's points after refineSelection() (if refined_)
  std::size_t node_size_ = 0;
  bool refined_ = false;
  std::size_t refined_size_ = 0; ///< the points refineSelection() kept (0: failed or none)

  bool shapes_ = false, normals_ = false;
  bool hide_back_faces_;
  bool vertices_dirty_ = true; ///< the cloud was updated: cull again at the next render
  Eigen::Vector3d culled_eye_; ///< the camera position of the last culling
  double spacing_ = 0;         ///< the sampling distance, input units
  std::vector<std::string> shape_ids_, text_ids_;
  int selections_saved_ = 0; ///< selection files written, for the next number
};

} // namespace hps_viewer
