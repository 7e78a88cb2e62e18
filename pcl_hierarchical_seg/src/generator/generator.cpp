#include <pcl_hierarchical_seg/generator/generator.h>
#include <pcl_hierarchical_seg/generator/model_catalog.h>
#include <pcl_hierarchical_seg/generator/random.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace hps::generator {

namespace {
// Independent random streams of one seed (see mixSeed).
enum Stream : std::uint64_t
{
  kSurfaceStream = 1,
  kNoiseStream = 2,
  kOutlierStream = 3,
  kShuffleStream = 4,
};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Largest-remainder apportionment of n points to the patches in proportion to their areas:
/// every count is within 1 of n * area / total, ties go to the lower label.
std::vector<std::size_t>
allocateByArea(std::size_t n, const std::vector<double>& areas)
{
  const double total = std::accumulate(areas.begin(), areas.end(), 0.0);
  std::vector<std::size_t> counts(areas.size());
  std::vector<std::pair<double, std::size_t>> remainders;
  std::size_t assigned = 0;
  for (std::size_t k = 0; k < areas.size(); ++k) {
    const double quota = static_cast<double>(n) * areas[k] / total;
    counts[k] = static_cast<std::size_t>(std::floor(quota));
    assigned += counts[k];
    remainders.emplace_back(-(quota - std::floor(quota)), k);
  }
  std::sort(remainders.begin(), remainders.end());
  for (std::size_t i = 0; assigned < n; ++i, ++assigned)
    ++counts[remainders[i % remainders.size()].second];
  return counts;
}

/// The acceptance probability of the uneven-density option: exp(-ln(ratio) (1 - t(p))) in
/// [1 / ratio, 1], with t a ramp along one direction plus a 1.5-period wave along another,
/// both scaled to the part's local bounds. Smooth in position, so that the density varies
/// over the part, not from point to point.
class DensityField
{
public:
  DensityField(const Eigen::AlignedBox3d& local_bounds, double uneven) :
    log_ratio_(std::log(1 + 9 * uneven))
  {
    ramp_ = Eigen::Vector3d(0.48, 0.6, 0.64).normalized();
    wave_ = Eigen::Vector3d(-0.8, 0.6, 0.1).normalized();
    rangeOf(local_bounds, ramp_, ramp_lo_, ramp_len_);
    rangeOf(local_bounds, wave_, wave_lo_, wave_len_);
  }
  double
  acceptance(const Eigen::Vector3d& p) const
  {
    const double s = std::clamp((ramp_.dot(p) - ramp_lo_) / ramp_len_, 0.0, 1.0);
    const double w = std::sin(2 * kPi * 1.5 * (wave_.dot(p) - wave_lo_) / wave_len_);
    const double t = 0.5 + 0.5 * (0.75 * (2 * s - 1) + 0.25 * w); // in [0, 1]
    return std::exp(-log_ratio_ * (1 - t));
  }

private:
  static void
  rangeOf(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& d, double& lo, double& len)
  {
    lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (int c = 0; c < 8; ++c) {
      const double v = d.dot(box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    len = std::max(hi - lo, std::numeric_limits<double>::min());
  }

  double log_ratio_;
  Eigen::Vector3d ramp_, wave_;
  double ramp_lo_ = 0, ramp_len_ = 1, wave_lo_ = 0, wave_len_ = 1;
};

Eigen::AlignedBox3d
modelBounds(const ModelDefinition& def, const Eigen::Isometry3d& pose)
{
  Eigen::AlignedBox3d box;
  for (const SurfacePatch& patch : def.patches)
    box.extend(patchBounds(patch.geometry, pose));
  return box;
}

struct SurfacePoint
{
  SurfaceSample sample;
  std::uint32_t label;
};

/// Area-uniform points, split over the patches by largest remainder.
std::vector<SurfacePoint>
sampleUniform(const ModelDefinition& def, const std::vector<double>& areas, std::size_t n,
              Random& random)
{
  std::vector<SurfacePoint> out;
  out.reserve(n);
  const std::vector<std::size_t> counts = allocateByArea(n, areas);
  for (std::size_t k = 0; k < counts.size(); ++k)
    for (std::size_t i = 0; i < counts[k]; ++i)
      out.push_back(
          { samplePatch(def.patches[k].geometry, random), static_cast<std::uint32_t>(k) });
  return out;
}

/// Area-uniform candidates thinned by the density field, until n are accepted: the density is
/// proportional to the acceptance, and the per-patch counts follow from it.
std::vector<SurfacePoint>
sampleUneven(const ModelDefinition& def, const std::vector<double>& areas, std::size_t n,
             const DensityField& field, Random& random)
{
  std::vector<double> cumulative(areas.size());
  std::partial_sum(areas.begin(), areas.end(), cumulative.begin());
  std::vector<SurfacePoint> out;
  out.reserve(n);
  while (out.size() < n) {
    const double pick = random.uniform() * cumulative.back();
    const auto k = static_cast<std::size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
    const std::size_t label = std::min(k, areas.size() - 1);
    SurfaceSample s = samplePatch(def.patches[label].geometry, random);
    if (random.uniform() < field.acceptance(s.position))
      out.push_back({ s, static_cast<std::uint32_t>(label) });
  }
  return out;
}

void
requireOption(bool ok, const std::string& message)
{
  if (!ok)
    throw std::invalid_argument(message);
}
} // namespace

void
validateOptions(const GeneratorOptions& o)
{
  constexpr std::size_t kMaxPoints = 1000000000;
  requireOption(o.points >= 1 && o.points <= kMaxPoints,
                "points must be between 1 and 1e9, got " + std::to_string(o.points));
  requireOption(std::isfinite(o.noise) && o.noise >= 0 && o.noise <= 1,
                "noise must be in [0, 1] (a fraction of the bounding-box diagonal), got " +
                    std::to_string(o.noise));
  requireOption(std::isfinite(o.outliers) && o.outliers >= 0 && o.outliers <= 10,
                "outliers must be in [0, 10] (a fraction of points), got " +
                    std::to_string(o.outliers));
  requireOption(std::isfinite(o.uneven_density) && o.uneven_density >= 0 &&
                    o.uneven_density <= 1,
                "uneven density must be in [0, 1], got " + std::to_string(o.uneven_density));
  requireOption(static_cast<double>(o.points) * (1 + o.outliers) < double(kOutlierLabel),
                "too many points with outliers");
}

std::vector<ModelInfo>
listModels()
{
  std::vector<ModelInfo> out;
  for (const CatalogEntry& entry : modelCatalog()) {
    const ModelDefinition def = entry.build();
    out.push_back({ entry.name, entry.description, def.patches.size(), def.closed() });
  }
  return out;
}

GeneratedModel
generateModel(const std::string& name, const GeneratorOptions& options)
{
  validateOptions(options);
  const ModelDefinition def = defineModel(name);
  const std::size_t n_patches = def.patches.size();
  std::vector<double> areas(n_patches);
  for (std::size_t k = 0; k < n_patches; ++k)
    areas[k] = patchArea(def.patches[k].geometry);

  Random surface_random(mixSeed(options.seed, kSurfaceStream));
  const std::vector<SurfacePoint> surface =
      options.uneven_density > 0
          ? sampleUneven(def, areas, options.points,
                         DensityField(modelBounds(def, Eigen::Isometry3d::Identity()),
                                      options.uneven_density),
                         surface_random)
          : sampleUniform(def, areas, options.points, surface_random);

  GeneratedModel model;
  model.name = def.name;
  model.description = def.description;
  model.options = options;
  model.closed = def.closed();
  const Eigen::AlignedBox3d bounds = modelBounds(def, def.pose);
  model.bbox_diagonal = bounds.diagonal().norm();

  model.patches.resize(n_patches);
  for (std::size_t k = 0; k < n_patches; ++k) {
    Patch& p = model.patches[k];
    p.label = static_cast<std::uint32_t>(k);
    p.type = patchType(def.patches[k].geometry);
    p.primitive = carrierPrimitive(posedPatch(def.patches[k].geometry, def.pose));
    p.role = def.patches[k].role;
    p.area = areas[k];
    p.orientation = orientationSign(def.patches[k].geometry);
  }

  // Surface points, posed, with noise; then the outliers; then one shuffle, so that the order
  // of the points says nothing about their labels.
  model.n_outliers =
      static_cast<std::size_t>(std::llround(options.outliers * double(options.points)));
  const std::size_t total = surface.size() + model.n_outliers;
  PointData& data = model.points;
  data.positions.reserve(total);
  data.normals.reserve(total);
  data.curvatures.reserve(total);
  model.labels.reserve(total);
  model.types.reserve(total);
  const double sigma = options.noise * model.bbox_diagonal;
  Random noise_random(mixSeed(options.seed, kNoiseStream));
  for (const SurfacePoint& s : surface) {
    Eigen::Vector3d p = def.pose * s.sample.position;
    if (sigma > 0) {
      // One statement per coordinate: the order of evaluation of arguments is unspecified.
      const double dx = noise_random.normal();
      const double dy = noise_random.normal();
      const double dz = noise_random.normal();
      p += sigma * Eigen::Vector3d(dx, dy, dz);
    }
    data.positions.push_back(p);
    data.normals.push_back(def.pose.linear() * s.sample.normal);
    data.curvatures.push_back(s.sample.curvatures);
    model.labels.push_back(s.label);
    model.types.push_back(static_cast<std::uint8_t>(model.patches[s.label].type));
    ++model.patches[s.label].n_points;
  }
  const double margin = 0.025 * model.bbox_diagonal;
  const Eigen::Vector3d lo = bounds.min().array() - margin, hi = bounds.max().array() + margin;
  Random outlier_random(mixSeed(options.seed, kOutlierStream));
  for (std::size_t i = 0; i < model.n_outliers; ++i) {
    const double x = outlier_random.uniform(lo.x(), hi.x());
    const double y = outlier_random.uniform(lo.y(), hi.y());
    const double z = outlier_random.uniform(lo.z(), hi.z());
    data.positions.emplace_back(x, y, z);
    data.normals.emplace_back(kNaN, kNaN, kNaN);
    data.curvatures.emplace_back(kNaN, kNaN);
    model.labels.push_back(kOutlierLabel);
    model.types.push_back(kOutlierType);
  }
  Random shuffle_random(mixSeed(options.seed, kShuffleStream));
  for (std::size_t i = total; i > 1; --i) { // Fisher-Yates, written out for reproducibility
    const std::size_t j = shuffle_random.below(i);
    std::swap(data.positions[i - 1], data.positions[j]);
    std::swap(data.normals[i - 1], data.normals[j]);
    std::swap(data.curvatures[i - 1], data.curvatures[j]);
    std::swap(model.labels[i - 1], model.labels[j]);
    std::swap(model.types[i - 1], model.types[j]);
  }
  return model;
}

} // namespace hps::generator
