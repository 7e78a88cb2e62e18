#include "hierarchy_viewer.h"

#include <pcl_hierarchical_seg/io/file_error.h>

#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/search/kdtree.h>
#include <pcl/visualization/pcl_visualizer.h>

#include <Eigen/Eigenvalues>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkLODActor.h>
#include <vtkMapper.h>
#include <vtkPolyData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <stdexcept>

#include "hierarchy_interactor_style.h"
#include "hierarchy_walk.h"
#include "primitive_shapes.h"

namespace hps_viewer {

namespace {

namespace fs = std::filesystem;
using namespace pcl::console;

const char* const kCloudId = "cloud";
const char* const kNormalsId = "normals";
constexpr double kShapeOpacity = 0.35;
/// A selection is shown refined when the local refinement keeps this share of its points.
constexpr double kKeptShare = 0.75;
constexpr double kZoom = 1.3; ///< the first view: closer than resetCamera's margin
const double kWhite[3] = { 1, 1, 1 };
const double kGrey[3] = { 0.7, 0.7, 0.7 };
const double kHighlight[3] = { 1, 0.9, 0 };     ///< the selection: bright yellow
const double kSavedText[3] = { 0.55, 0.85, 1 }; ///< the note that the saved segments show
/// Points without a segment: grey, as black would vanish into the background.
const pcl::RGB kUnassigned(128, 128, 128);

/// A colour of the cloud behind a selection: the segment's, darkened towards grey.
pcl::RGB
dimmed(const pcl::RGB& c)
{
  const auto dim = [](std::uint8_t v) { return static_cast<std::uint8_t>(0.3 * v + 25); };
  return pcl::RGB(dim(c.r), dim(c.g), dim(c.b));
}

const char*
typeName(const pcl::SegmentPrimitive& p)
{
  return p.fitted ? hps::toString(p.type) : "unfitted";
}

std::string
format(const char* pattern, ...) __attribute__((format(printf, 1, 2)));

std::string
format(const char* pattern, ...)
{
  char buffer[512];
  va_list args;
  va_start(args, pattern);
  std::vsnprintf(buffer, sizeof buffer, pattern, args);
  va_end(args);
  return buffer;
}

/// "6 plane, 4 cylinder": the segments per type, in PrimitiveType order.
std::string
typeCounts(const std::vector<pcl::SegmentPrimitive>& primitives)
{
  std::map<std::string, std::size_t> counts;
  std::vector<std::string> order;
  for (const pcl::SegmentPrimitive& p : primitives)
    if (counts[typeName(p)]++ == 0)
      order.emplace_back(typeName(p));
  std::sort(order.begin(), order.end(), [&](const std::string& a, const std::string& b) {
    return counts[a] != counts[b] ? counts[a] > counts[b] : a < b;
  });
  std::string out;
  for (const std::string& name : order)
    out += (out.empty() ? "" : ", ") + std::to_string(counts[name]) + " " + name;
  return out;
}

} // namespace

HierarchyViewer::HierarchyViewer(Segmentation& segmentation,
                                 pcl::PointCloud<pcl::PointXYZ>::ConstPtr cloud,
                                 std::vector<pcl::PointIndices> clusters,
                                 const ViewerOptions& options,
                                 std::optional<SavedSegmentation> saved) :
  segmentation_(segmentation),
  cloud_(std::move(cloud)), options_(options), params_(segmentation.getParameters()),
  clusters_(std::move(clusters)), saved_(std::move(saved)),
  hide_back_faces_(!options.back_faces)
{
  if (saved_ && saved_->labels.size() != cloud_->size())
    throw std::invalid_argument("the saved labels do not match the cloud's points");
  const pcl::Indices& rows = segmentation_.getTreePointIndices();
  tree_points_.reset(new pcl::PointCloud<pcl::PointXYZ>);
  display_.reset(new pcl::PointCloud<pcl::PointXYZRGB>);
  for (const pcl::index_t i : rows) {
    tree_points_->push_back((*cloud_)[i]);
    pcl::PointXYZRGB p;
    p.getVector3fMap() = (*cloud_)[i].getVector3fMap();
    display_->push_back(p);
  }
  search_ = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  search_->setInputCloud(tree_points_);

  auto* style = HierarchyInteractorStyle::New();
  style->setKeyHandler([this](const std::string& key) { return handleKey(key); });
  style->setWheelHandler([this](int direction) { walk(direction); });
  style->setHelpHandler([] { printKeys(); });
  int argc = 1;
  char program[] = "hps_viewer";
  char* argv[] = { program, nullptr };
  viewer_ = std::make_shared<pcl::visualization::PCLVisualizer>(
      argc, argv, "hps_viewer: " + fs::path(options_.input).filename().string(), style);
  if (options_.offscreen)
    viewer_->getRenderWindow()->SetOffScreenRendering(1);
  viewer_->setSize(options_.width, options_.height);
  viewer_->setBackgroundColor(0, 0, 0);
  viewer_->registerPointPickingCallback(
      [this](const pcl::visualization::PointPickingEvent& e) { onPick(e); });

  updateColours();
  viewer_->addPointCloud<pcl::PointXYZRGB>(
      display_, pcl::visualization::PointCloudColorHandlerRGBField<pcl::PointXYZRGB>(display_),
      kCloudId);
  setInitialCamera();
  auto callback = vtkSmartPointer<vtkCallbackCommand>::New();
  callback->SetCallback(&HierarchyViewer::onRenderStart);
  callback->SetClientData(this);
  viewer_->getRendererCollection()->GetFirstRenderer()->AddObserver(vtkCommand::StartEvent,
                                                                    callback);
  updateTexts();
}

HierarchyViewer::~HierarchyViewer() = default;

void
HierarchyViewer::setInitialCamera()
{
  // Look along the cloud's thinnest direction, tilted towards the two others, so that a
  // plate shows its face and its holes' walls.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : *tree_points_)
    centroid += p.getVector3fMap().cast<double>();
  centroid /= static_cast<double>(tree_points_->size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : *tree_points_) {
    const Eigen::Vector3d d = p.getVector3fMap().cast<double>() - centroid;
    covariance += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Matrix3d& axes = solver.eigenvectors(); // ascending variance
  Eigen::Vector3d view = (axes.col(0) + 0.7 * axes.col(1) + 0.5 * axes.col(2)).normalized();
  // From the side most normals face: back faces are hidden, and a scan seen from one side
  // (a depth camera's, oriented either way) would otherwise show nothing from half the
  // directions an eigenvector's sign can give. A closed part faces both ways about equally.
  std::ptrdiff_t facing = 0;
  for (const Eigen::Vector3d& n : segmentation_.getPointGeometry().data.normals)
    facing += n.dot(view) >= 0 ? 1 : -1;
  if (facing < 0)
    view = -view;
  const Eigen::Vector3d up = axes.col(1) - axes.col(1).dot(view) * view;
  const double distance = 2.0 * segmentation_.getFrame().scale;
  const Eigen::Vector3d eye = centroid + distance * view;
  viewer_->setCameraPosition(eye.x(), eye.y(), eye.z(), centroid.x(), centroid.y(),
                             centroid.z(), up.x(), up.y(), up.z());
  viewer_->resetCamera(); // keeps the direction, fits the distance
  vtkCamera* camera = viewer_->getRendererCollection()->GetFirstRenderer()->GetActiveCamera();
  camera->Zoom(kZoom);
  if (options_.turn != 0) {
    camera->Azimuth(options_.turn);
    camera->OrthogonalizeViewUp();
  }

  // Points as large as their spacing on screen, so that a surface looks closed and the far
  // side of a thin part does not show through (PCL's '+' / '-' change it).
  const double pixels_per_unit = // Zoom() narrowed the view angle
      options_.height /
      (2 * camera->GetDistance() * std::tan(camera->GetViewAngle() * M_PI / 360.0));
  // Distance to the k_graph-th neighbour is about sqrt(k / pi) spacings on a surface.
  spacing_ = segmentation_.getPointGeometry().spacing * segmentation_.getFrame().scale /
             std::sqrt(static_cast<double>(params_.k_graph) / M_PI);
  // Random samples leave gaps at 1 spacing; at 2.3 a surface is nearly closed.
  const double size = std::clamp(std::round(2.3 * spacing_ * pixels_per_unit), 2.0, 20.0);
  viewer_->setPointCloudRenderingProperties(pcl::visualization::PCL_VISUALIZER_POINT_SIZE, size,
                                            kCloudId);
}

void
HierarchyViewer::onRenderStart(vtkObject*, unsigned long, void* self, void*)
{
  static_cast<HierarchyViewer*>(self)->cullBackFaces();
}

vtkPolyData*
HierarchyViewer::cloudData() const
{
  const auto actor = viewer_->getCloudActorMap()->find(kCloudId);
  if (actor == viewer_->getCloudActorMap()->end() || !actor->second.actor->GetMapper())
    return nullptr;
  return vtkPolyData::SafeDownCast(actor->second.actor->GetMapper()->GetInputAsDataSet());
}

void
HierarchyViewer::cullBackFaces()
{
  vtkPolyData* data = cloudData();
  if (data == nullptr || data->GetNumberOfPoints() != static_cast<vtkIdType>(display_->size()))
    return;
  vtkCamera* camera = viewer_->getRendererCollection()->GetFirstRenderer()->GetActiveCamera();
  const Eigen::Vector3d eye(camera->GetPosition());
  if (!vertices_dirty_ && eye == culled_eye_)
    return;
  const Eigen::Vector3d projection(camera->GetDirectionOfProjection());
  const bool parallel = camera->GetParallelProjection() != 0;
  const std::vector<Eigen::Vector3d>& normals = segmentation_.getPointGeometry().data.normals;
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->AllocateEstimate(static_cast<vtkIdType>(display_->size()), 1);
  for (std::size_t p = 0; p < display_->size(); ++p) {
    const Eigen::Vector3d towards =
        parallel ? Eigen::Vector3d(-projection)
                 : Eigen::Vector3d(eye - (*display_)[p].getVector3fMap().cast<double>());
    if (hide_back_faces_ && p < normals.size() && normals[p].dot(towards) < 0)
      continue;
    cells->InsertNextCell(1);
    cells->InsertCellPoint(static_cast<vtkIdType>(p));
  }
  data->SetVerts(cells);
  data->Modified();
  culled_eye_ = eye;
  vertices_dirty_ = false;
}

std::size_t
HierarchyViewer::frontMostPoint(const Eigen::Vector3f& picked) const
{
  vtkCamera* camera = viewer_->getRendererCollection()->GetFirstRenderer()->GetActiveCamera();
  const Eigen::Vector3d eye(camera->GetPosition());
  const Eigen::Vector3d ray = camera->GetParallelProjection() != 0
                                  ? Eigen::Vector3d(camera->GetDirectionOfProjection())
                                  : Eigen::Vector3d(picked.cast<double>() - eye).normalized();
  const Eigen::Vector3d origin = camera->GetParallelProjection() != 0
                                     ? Eigen::Vector3d(picked.cast<double>() - 1e3 * ray)
                                     : eye;
  const std::vector<Eigen::Vector3d>& normals = segmentation_.getPointGeometry().data.normals;
  const double radius = 1.5 * spacing_;
  std::size_t best = display_->size();
  double best_depth = std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < tree_points_->size(); ++p) {
    const Eigen::Vector3d d = (*tree_points_)[p].getVector3fMap().cast<double>() - origin;
    const double depth = d.dot(ray);
    if (depth >= best_depth || (d - depth * ray).squaredNorm() > radius * radius)
      continue;
    if (hide_back_faces_ && p < normals.size() && normals[p].dot(ray) > 0)
      continue; // hidden
    best = p;
    best_depth = depth;
  }
  return best;
}

// ---- selection -------------------------------------------------------------------------

void
HierarchyViewer::onPick(const pcl::visualization::PointPickingEvent& event)
{
  // The event's index counts the points of whatever was rendered without NaNs: find the
  // input point from the coordinates instead, as pcl_viewer does.
  pcl::PointXYZ picked;
  event.getPoint(picked.x, picked.y, picked.z);
  if (event.getPointIndex() < 0 || !std::isfinite(picked.x))
    return;
  std::size_t row = frontMostPoint(picked.getVector3fMap());
  if (row >= tree_points_->size()) { // nothing near the ray: the point VTK picked
    pcl::Indices nearest(1);
    std::vector<float> distances(1);
    if (search_->nearestKSearch(picked, 1, nearest, distances) < 1)
      return;
    row = static_cast<std::size_t>(nearest[0]);
  }
  const pcl::index_t index = segmentation_.getTreePointIndices()[row];
  print_info("Picked point ");
  print_value("%d", index);
  print_info(" (%g, %g, %g)\n", picked.x, picked.y, picked.z);
  selectPoint(index);
}

bool
HierarchyViewer::selectPoint(pcl::index_t index)
{
  const hps::NodeId leaf = segmentation_.getLeafOfPoint(index);
  const hps::ClusterTree& tree = segmentation_.getHierarchy();
  std::vector<hps::NodeId> steps = selectionSteps(tree, leaf);
  if (steps.empty())
    return false;
  picked_ = index;
  steps_ = std::move(steps);
  const std::vector<std::uint32_t>& labels = shownLabels();
  step_ = startingStep(tree, steps_, segmentation_.getTreePointIndices(), labels,
                       labels[static_cast<std::size_t>(index)]);
  refineSelection();
  return true;
}

void
HierarchyViewer::walk(int steps)
{
  if (steps_.empty()) {
    print_info("Nothing selected: Shift+click a point first\n");
    return;
  }
  const long target =
      std::clamp(static_cast<long>(step_) + steps, 0L, static_cast<long>(steps_.size()) - 1);
  if (static_cast<std::size_t>(target) == step_)
    return;
  step_ = static_cast<std::size_t>(target);
  refineSelection();
}

void
HierarchyViewer::clearSelection()
{
  picked_ = -1;
  steps_.clear();
  selected_.clear();
  node_size_ = 0;
  refined_ = false;
  refined_size_ = 0;
  updateColours();
  updateTexts();
}

void
HierarchyViewer::refineSelection()
{
  const hps::NodeId node = steps_[step_];
  node_size_ = segmentation_.getHierarchy().size(node);
  // A small node can dissolve into its neighbours under the local Algorithm 2, and a node
  // that spans several faces (its primitive a poor compromise) gives most of its points back
  // to the segments around it: show such a node as it is in the tree, so that the walk keeps
  // growing.
  const bool ok = segmentation_.refineSelection(node, selected_);
  refined_size_ = ok ? selected_.size() : 0;
  refined_ = refined_size_ > 0 &&
             static_cast<double>(refined_size_) >= kKeptShare * static_cast<double>(node_size_);
  if (!refined_)
    segmentation_.segmentAtNode(node, selected_);
  const hps::ClusterTree& tree = segmentation_.getHierarchy();
  print_info("Selected node ");
  print_value("%u", node);
  print_info(" (step %zu of %zu): %s, %s, relative rms %.3g, merge cost %.3g\n", step_ + 1,
             steps_.size(),
             tree.hasPrimitive(node) ? hps::toString(tree.type(node)) : "no primitive",
             sizeDescription().c_str(), tree.relativeRms(node), tree.mergeCost(node));
  updateColours();
  updateTexts();
}

std::string
HierarchyViewer::sizeDescription() const
{
  if (!refined_ && refined_size_ == 0)
    return format("%zu points (unrefined: the local refinement dissolves it)", node_size_);
  if (!refined_)
    return format("%zu points (unrefined: one primitive keeps only %zu)", node_size_,
                  refined_size_);
  return format("%zu points, %zu after local refinement", node_size_, selected_.size());
}

// ---- the cut ---------------------------------------------------------------------------

const std::vector<std::uint32_t>&
HierarchyViewer::shownLabels() const
{
  return showingSaved() ? saved_->labels : segmentation_.getPointLabels();
}

const std::vector<pcl::SegmentPrimitive>&
HierarchyViewer::shownPrimitives() const
{
  return showingSaved() ? saved_->primitives : segmentation_.getSegmentPrimitives();
}

pcl::RGB
HierarchyViewer::segmentColour(std::size_t s) const
{
  if (showingSaved())
    return s < saved_->colours.size() ? saved_->colours[s] : kUnassigned;
  return pcl::segmentColour(static_cast<std::uint32_t>(s));
}

pcl::RGB
HierarchyViewer::labelColour(std::uint32_t label) const
{
  return label == hps::kUnlabelled ? kUnassigned : segmentColour(label);
}

void
HierarchyViewer::leaveSaved()
{
  if (!showingSaved())
    return;
  showing_saved_ = false;
  print_info("Leaving the saved segmentation (%s): the cut keys show live cuts of the "
             "recomputed tree from now on\n",
             saved_->source.c_str());
}

std::string
HierarchyViewer::cutDescription() const
{
  if (showingSaved())
    return "the saved segmentation ([ ] m: live cut of the recomputed tree)";
  switch (params_.cut) {
  case hps::CutMethod::InlierTest:
    return format("inlier_test, distance factor %.3g", params_.distance_factor);
  case hps::CutMethod::StopAtFirstViolation:
  case hps::CutMethod::SkipViolatingMerges:
    return format("%s, epsilon %.3g", hps::toString(params_.cut), params_.epsilon);
  case hps::CutMethod::SegmentCount:
    return format("segment_count, %zu segments", params_.segment_count);
  }
  return "";
}

void
HierarchyViewer::changeCut(int direction)
{
  leaveSaved();
  const hps::SegmentationParameters previous = params_;
  const double factor = direction > 0 ? 1.5 : 1 / 1.5;
  switch (params_.cut) {
  case hps::CutMethod::InlierTest:
    params_.distance_factor *= factor;
    break;
  case hps::CutMethod::StopAtFirstViolation:
  case hps::CutMethod::SkipViolatingMerges:
    params_.epsilon *= factor;
    break;
  case hps::CutMethod::SegmentCount:
    if (direction > 0 && params_.segment_count <= 1)
      return;
    params_.segment_count = direction > 0
                                ? params_.segment_count - 1
                                : std::min(params_.segment_count + 1, tree_points_->size());
    break;
  }
  recut(previous);
}

void
HierarchyViewer::nextCutMethod()
{
  const std::size_t shown = segmentCount(); // segment_count starts at what is shown
  leaveSaved();
  const hps::SegmentationParameters previous = params_;
  switch (params_.cut) {
  case hps::CutMethod::InlierTest:
    params_.cut = hps::CutMethod::StopAtFirstViolation;
    break;
  case hps::CutMethod::StopAtFirstViolation:
    params_.cut = hps::CutMethod::SkipViolatingMerges;
    break;
  case hps::CutMethod::SkipViolatingMerges:
    params_.cut = hps::CutMethod::SegmentCount;
    params_.segment_count = std::max<std::size_t>(shown, 1); // start where we are
    break;
  case hps::CutMethod::SegmentCount:
    params_.cut = hps::CutMethod::InlierTest;
    break;
  }
  recut(previous);
}

void
HierarchyViewer::recut(const hps::SegmentationParameters& previous)
{
  print_highlight("Re-cutting ");
  print_info("(%s) ", cutDescription().c_str());
  std::fflush(stdout);
  std::vector<pcl::PointIndices> clusters;
  try {
    hps::validateParameters(params_);
    segmentation_.setParameters(params_);
    segmentation_.extract(clusters);
  } catch (const std::exception& e) {
    print_error("[hps_viewer] %s\n", e.what());
  }
  if (clusters.empty()) {
    print_info("[failed: back to the previous cut]\n");
    params_ = previous;
    segmentation_.setParameters(params_);
    segmentation_.extract(clusters); // the tree is cached: a cheap re-cut
  } else {
    print_info("[done : ");
    print_value("%zu", clusters.size());
    print_info(" segments, %s]\n", typeCounts(segmentation_.getSegmentPrimitives()).c_str());
  }
  clusters_ = std::move(clusters);
  if (!steps_.empty())
    refineSelection(); // the local refinement involves the neighbouring segments
  updateColours();
  updateShapes();
  updateTexts();
}

// ---- drawing ---------------------------------------------------------------------------

void
HierarchyViewer::updateColours()
{
  const std::vector<std::uint32_t>& labels = shownLabels();
  const pcl::Indices& rows = segmentation_.getTreePointIndices();
  std::vector<bool> chosen(cloud_->size(), false);
  for (const pcl::index_t i : selected_)
    chosen[static_cast<std::size_t>(i)] = true;
  const bool selecting = !selected_.empty();
  for (std::size_t p = 0; p < rows.size(); ++p) {
    const auto input = static_cast<std::size_t>(rows[p]);
    pcl::RGB c = labelColour(labels[input]);
    if (selecting)
      c = chosen[input] ? pcl::RGB(255, 230, 0) : dimmed(c);
    (*display_)[p].r = c.r;
    (*display_)[p].g = c.g;
    (*display_)[p].b = c.b;
  }
  if (!viewer_ || !viewer_->contains(kCloudId))
    return;
  // PCL appends vertices to the cells it finds: give it none, so it makes one per point;
  // the next render culls them again.
  if (vtkPolyData* data = cloudData())
    data->SetVerts(vtkSmartPointer<vtkCellArray>::New());
  vertices_dirty_ = true;
  viewer_->updatePointCloud<pcl::PointXYZRGB>(
      display_, pcl::visualization::PointCloudColorHandlerRGBField<pcl::PointXYZRGB>(display_),
      kCloudId);
}

void
HierarchyViewer::updateShapes()
{
  for (const std::string& id : shape_ids_)
    viewer_->removeShape(id);
  shape_ids_.clear();
  if (!shapes_)
    return;
  const std::vector<pcl::SegmentPrimitive>& primitives = shownPrimitives();
  const std::vector<pcl::PointIndices>& clusters = shownClusters();
  for (std::size_t s = 0; s < primitives.size() && s < clusters.size(); ++s) {
    const std::string id = "primitive_" + std::to_string(s);
    if (addPrimitiveShape(*viewer_, primitives[s], *cloud_, clusters[s].indices, id,
                          segmentColour(s), kShapeOpacity))
      shape_ids_.push_back(id);
  }
}

void
HierarchyViewer::addText(const std::string& text, int x, int y, int size, const double rgb[3],
                         bool fixed)
{
  const std::string id = "text_" + std::to_string(text_ids_.size());
  viewer_->addText(text, x, y, size, rgb[0], rgb[1], rgb[2], id);
  text_ids_.push_back(id);
  const auto actor = viewer_->getShapeActorMap()->find(id);
  if (!fixed || actor == viewer_->getShapeActorMap()->end())
    return;
  if (auto* text_actor = vtkTextActor::SafeDownCast(actor->second))
    text_actor->GetTextProperty()->SetFontFamilyToCourier(); // aligned legend columns
}

void
HierarchyViewer::updateTexts()
{
  for (const std::string& id : text_ids_)
    viewer_->removeShape(id);
  text_ids_.clear();
  if (!options_.text)
    return;
  const int* size = viewer_->getRenderWindow()->GetSize();
  const int height = size[1] > 0 ? size[1] : options_.height;

  // Top left: what is shown, then one line per segment in its colour (the legend).
  const std::vector<pcl::SegmentPrimitive>& primitives = shownPrimitives();
  int y = height - 24;
  addText(format("%s: %zu points, %zu segments (%s)",
                 fs::path(options_.input).filename().c_str(), tree_points_->size(),
                 primitives.size(), typeCounts(primitives).c_str()),
          10, y, 15, kWhite, false);
  if (showingSaved()) {
    y -= 18;
    addText(format("SAVED segmentation: %s, %s; the tree is recomputed", saved_->source.c_str(),
                   saved_->details.c_str()),
            10, y, 13, kSavedText, false);
  } else if (saved_) {
    y -= 18;
    addText("LIVE cut of the recomputed tree (not the saved segmentation)", 10, y, 13,
            kSavedText, false);
  }
  const int line = 15;
  const int rows = std::max(1, (y - 110) / line);
  y -= 6;
  for (std::size_t s = 0; s < primitives.size(); ++s) {
    y -= line;
    if (static_cast<int>(s) == rows - 1 && primitives.size() > static_cast<std::size_t>(rows)) {
      addText(format("... %zu smaller segments", primitives.size() - s), 10, y, 13, kGrey,
              true);
      break;
    }
    const pcl::RGB c = segmentColour(s);
    const double rgb[3] = { c.r / 255.0, c.g / 255.0, c.b / 255.0 };
    const std::size_t id = showingSaved() ? saved_->ids[s] : s;
    addText(format("%3zu %-9s %7zu pts  rms %.1e", id, typeName(primitives[s]),
                   primitives[s].size, primitives[s].rms),
            10, y, 13, rgb, true);
  }

  // Bottom: the selection, then the status line.
  if (!steps_.empty()) {
    const hps::ClusterTree& tree = segmentation_.getHierarchy();
    const hps::NodeId node = steps_[step_];
    addText(format("Selection: point %d, node %u, step %zu of %zu (Ctrl+wheel or PgUp/PgDn)",
                   picked_, node, step_ + 1, steps_.size()),
            10, 52, 14, kHighlight, false);
    addText(format("%s, %s, relative rms %.2e, merge cost %.2e",
                   tree.hasPrimitive(node) ? hps::toString(tree.type(node)) : "no primitive",
                   sizeDescription().c_str(), tree.relativeRms(node), tree.mergeCost(node)),
            10, 32, 14, kHighlight, false);
  }
  addText(format("cut: %s   [ ] coarser/finer  m: next cut  v: shapes %s  n: normals %s  "
                 "b: back faces %s  Shift+click: select  h: help",
                 cutDescription().c_str(), shapes_ ? "on" : "off", normals_ ? "on" : "off",
                 hide_back_faces_ ? "hidden" : "shown"),
          10, 10, 12, kGrey, false);
}

void
HierarchyViewer::toggleShapes()
{
  shapes_ = !shapes_;
  updateShapes();
  updateTexts();
}

void
HierarchyViewer::toggleNormals()
{
  normals_ = !normals_;
  if (!normals_) {
    viewer_->removePointCloud(kNormalsId);
  } else {
    // The core's oriented normals (its frame only scales and shifts: same directions).
    pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
    for (const Eigen::Vector3d& n : segmentation_.getPointGeometry().data.normals)
      normals->push_back(pcl::Normal(static_cast<float>(n.x()), static_cast<float>(n.y()),
                                     static_cast<float>(n.z())));
    const int level = std::max<int>(1, static_cast<int>(tree_points_->size() / 3000));
    const double length = 0.02 * segmentation_.getFrame().scale;
    viewer_->addPointCloudNormals<pcl::PointXYZ, pcl::Normal>(tree_points_, normals, level,
                                                              length, kNormalsId);
    viewer_->setPointCloudRenderingProperties(pcl::visualization::PCL_VISUALIZER_COLOR, 0.8,
                                              0.8, 0.8, kNormalsId);
    const auto actor = viewer_->getCloudActorMap()->find(kNormalsId);
    if (actor != viewer_->getCloudActorMap()->end())
      actor->second.actor->PickableOff(); // picking goes to the points
  }
  updateTexts();
}

void
HierarchyViewer::toggleBackFaces()
{
  hide_back_faces_ = !hide_back_faces_;
  vertices_dirty_ = true;
  print_info("Back faces %s\n", hide_back_faces_ ? "hidden" : "shown");
  updateTexts();
}

// ---- files -----------------------------------------------------------------------------

std::string
HierarchyViewer::saveSelection()
{
  if (selected_.empty()) {
    print_info("Nothing selected: Shift+click a point first\n");
    return "";
  }
  std::error_code ec;
  fs::path path;
  do
    path = fs::current_path(ec) / ("selection_" + std::to_string(selections_saved_++) + ".pcd");
  while (fs::exists(path, ec));
  pcl::PointCloud<pcl::PointXYZ> points;
  for (const pcl::index_t i : selected_)
    points.push_back((*cloud_)[i]);
  try {
    hps::writeFileAtomicallyOrThrow(path.string(), [&](const std::string& temporary) {
      if (pcl::io::savePCDFileBinary(temporary, points) != 0)
        throw std::runtime_error("PCL's writer failed");
    });
  } catch (const std::exception& e) {
    print_error("[hps_viewer] %s\n", e.what());
    return "";
  }
  print_info("Saved the selection (");
  print_value("%zu", points.size());
  print_info(" points of node %u) to ", steps_[step_]);
  print_value("%s\n", path.c_str());
  return path.string();
}

bool
HierarchyViewer::saveScreenshot(const std::string& path)
{
  viewer_->setShowFPS(false);
  viewer_->setSize(options_.width, options_.height);
  updateTexts();
  viewer_->spinOnce(1, true);
  std::error_code ec;
  fs::remove(path, ec);
  viewer_->saveScreenshot(path);
  return fs::is_regular_file(path, ec) && fs::file_size(path, ec) > 0;
}

// ---- interaction -----------------------------------------------------------------------

void
HierarchyViewer::printKeys()
{
  print_info(
      "| hps_viewer keys (PCL's own follow with 'h'):\n"
      "|   SHIFT + left click  : select the clicked point's cluster (tree leaf)\n"
      "|   CTRL or SHIFT + wheel, PageUp / PageDown, Up / Down :\n"
      "|                         grow / shrink the selection along the leaf-to-root "
      "path\n"
      "|   d                   : clear the selection\n"
      "|   s                   : save the selection as selection_<n>.pcd in the "
      "working directory\n"
      "|   [ / ]               : coarser / finer cut (epsilon or inlier tolerance x / "
      "1.5, segments -/+ 1)\n"
      "|   m                   : next cut method (inlier_test, stop_at_first_violation,\n"
      "|                         skip_violating_merges, segment_count)\n"
      "|   v                   : show / hide the segments' fitted primitives\n"
      "|   n                   : show / hide the normals (a subsample)\n"
      "|   b                   : hide / show the points facing away (back faces)\n"
      "|   h                   : this help;  q : quit\n");
}

namespace {

/// The viewer's keys (VTK key symbols) and what they do.
const std::map<std::string, void (*)(HierarchyViewer&)>&
keyActions()
{
  static const std::map<std::string, void (*)(HierarchyViewer&)> actions = {
    { "Prior", [](HierarchyViewer& v) { v.walk(+1); } },
    { "Up", [](HierarchyViewer& v) { v.walk(+1); } },
    { "Next", [](HierarchyViewer& v) { v.walk(-1); } },
    { "Down", [](HierarchyViewer& v) { v.walk(-1); } },
    { "d", [](HierarchyViewer& v) { v.clearSelection(); } },
    { "s", [](HierarchyViewer& v) { v.saveSelection(); } },
    { "bracketleft", [](HierarchyViewer& v) { v.changeCut(+1); } },
    { "bracketright", [](HierarchyViewer& v) { v.changeCut(-1); } },
    { "m", [](HierarchyViewer& v) { v.nextCutMethod(); } },
    { "v", [](HierarchyViewer& v) { v.toggleShapes(); } },
    { "n", [](HierarchyViewer& v) { v.toggleNormals(); } },
    { "b", [](HierarchyViewer& v) { v.toggleBackFaces(); } },
  };
  return actions;
}

} // namespace

bool
HierarchyViewer::isKey(const std::string& key)
{
  return keyActions().count(key) > 0;
}

bool
HierarchyViewer::handleKey(const std::string& key)
{
  const auto action = keyActions().find(key);
  if (action == keyActions().end())
    return false;
  action->second(*this);
  viewer_->getRenderWindow()->Render();
  return true;
}

void
HierarchyViewer::run()
{
  viewer_->spin();
}

} // namespace hps_viewer
