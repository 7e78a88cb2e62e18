#include <pcl_hierarchical_seg/generator/atomic_file.h>
#include <pcl_hierarchical_seg/ground_truth_io.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <stdexcept>

namespace hps {

namespace {
struct RequiredField
{
  const char* name;
  std::uint8_t datatype;
};

constexpr RequiredField kFields[] = {
  { "x", pcl::PCLPointField::FLOAT32 },        { "y", pcl::PCLPointField::FLOAT32 },
  { "z", pcl::PCLPointField::FLOAT32 },        { "normal_x", pcl::PCLPointField::FLOAT32 },
  { "normal_y", pcl::PCLPointField::FLOAT32 }, { "normal_z", pcl::PCLPointField::FLOAT32 },
  { "label", pcl::PCLPointField::UINT32 },     { "type", pcl::PCLPointField::UINT8 },
};

/// "F 4", "U 1", ...: a field's type as the PCD header writes it (TYPE and SIZE).
std::string
datatypeName(std::uint8_t datatype)
{
  // Indexed by pcl::PCLPointField::PointFieldTypes: INT8 = 1 .. FLOAT64 = 8.
  static const char* const kNames[] = { "?",   "I 1", "U 1", "I 2", "U 2",
                                        "I 4", "U 4", "F 4", "F 8" };
  return datatype < std::size(kNames) ? kNames[datatype] : "an unknown type";
}

[[noreturn]] void
fail(const std::string& path, const std::string& why)
{
  throw std::runtime_error("ground-truth PCD '" + path + "': " + why);
}

/// Every field the point type needs, with its exact type: PCL's conversion would otherwise
/// leave a missing or mistyped field at zero with a warning.
void
checkFields(const std::string& path, const pcl::PCLPointCloud2& blob)
{
  for (const RequiredField& required : kFields) {
    const auto it =
        std::find_if(blob.fields.begin(), blob.fields.end(),
                     [&](const pcl::PCLPointField& f) { return f.name == required.name; });
    if (it == blob.fields.end())
      fail(path,
           std::string("missing field '") + required.name + "' (not a ground-truth cloud?)");
    if (it->datatype != required.datatype || it->count != 1)
      fail(path, std::string("field '") + required.name + "' is " + datatypeName(it->datatype) +
                     " x " + std::to_string(it->count) + ", expected " +
                     datatypeName(required.datatype) + " x 1");
  }
}
} // namespace

pcl::PointCloud<PointGroundTruth>
toGroundTruthCloud(const generator::GeneratedModel& model)
{
  const PointData& data = model.points;
  pcl::PointCloud<PointGroundTruth> cloud;
  cloud.resize(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    PointGroundTruth& p = cloud[i];
    p.getVector3fMap() = data.positions[i].cast<float>();
    p.getNormalVector3fMap() = data.normals[i].cast<float>();
    p.label = model.labels[i];
    p.type = model.types[i];
  }
  cloud.width = static_cast<std::uint32_t>(data.size());
  cloud.height = 1;
  cloud.is_dense = model.n_outliers == 0; // outliers carry NaN normals
  return cloud;
}

void
writeGroundTruthPcd(const std::string& path, const generator::GeneratedModel& model,
                    bool binary)
{
  const pcl::PointCloud<PointGroundTruth> cloud = toGroundTruthCloud(model);
  generator::writeFileAtomically(path, [&](const std::string& temporary) {
    pcl::PCDWriter writer;
    const int status =
        binary ? writer.writeBinary(temporary, cloud) : writer.writeASCII(temporary, cloud, 9);
    if (status < 0)
      throw std::runtime_error("the PCD writer failed");
  });
}

GroundTruthCloud
readGroundTruthPcd(const std::string& path)
{
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    fail(path, "no such file");
  // The header first: PCL 1.13's PCDReader::read crashes on a file without one (a text file
  // that is not a PCD), and the fields can be checked before the body is read.
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  if (reader.readHeader(path, blob) < 0 || blob.fields.empty())
    fail(path, "not a PCD file (no valid header)");
  checkFields(path, blob);
  if (reader.read(path, blob) < 0)
    fail(path, "not a readable PCD file (corrupt or truncated?)");
  pcl::PointCloud<PointGroundTruth> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  GroundTruthCloud out;
  out.points.positions.reserve(cloud.size());
  out.points.normals.reserve(cloud.size());
  out.labels.reserve(cloud.size());
  out.types.reserve(cloud.size());
  for (const PointGroundTruth& p : cloud) {
    if (p.type > static_cast<std::uint8_t>(PrimitiveType::Torus) &&
        p.type != generator::kOutlierType)
      fail(path, "type code " + std::to_string(p.type) + " is not 0-4 or 255");
    out.points.positions.push_back(p.getVector3fMap().cast<double>());
    out.points.normals.push_back(p.getNormalVector3fMap().cast<double>());
    out.labels.push_back(p.label);
    out.types.push_back(p.type);
  }
  return out;
}

} // namespace hps
