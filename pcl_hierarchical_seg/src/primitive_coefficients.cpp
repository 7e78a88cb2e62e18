#include <pcl_hierarchical_seg/primitive_coefficients.h>

#include <cmath>

namespace hps {

namespace {
void
append(std::vector<float>& out, const Eigen::Vector3d& v)
{
  out.push_back(static_cast<float>(v.x()));
  out.push_back(static_cast<float>(v.y()));
  out.push_back(static_cast<float>(v.z()));
}

Eigen::Vector3d
vec3At(const std::vector<float>& v, std::size_t i)
{
  return Eigen::Vector3d(v[i], v[i + 1], v[i + 2]);
}

std::optional<Primitive>
fail(std::string* error, const std::string& why)
{
  if (error)
    *error = why;
  return std::nullopt;
}

/// Normalises a direction read from a file; false for a zero vector.
bool
unitDirection(Eigen::Vector3d& v)
{
  const double len = v.norm();
  if (!(len > 0))
    return false;
  v /= len;
  return true;
}
} // namespace

std::size_t
coefficientCount(PrimitiveType type)
{
  switch (type) {
  case PrimitiveType::Plane:
  case PrimitiveType::Sphere:
    return 4;
  case PrimitiveType::Cylinder:
  case PrimitiveType::Cone:
    return 7;
  case PrimitiveType::Torus:
    return 8;
  }
  return 0;
}

std::optional<pcl::SacModel>
sacModelOf(PrimitiveType type)
{
  switch (type) {
  case PrimitiveType::Plane:
    return pcl::SACMODEL_PLANE;
  case PrimitiveType::Sphere:
    return pcl::SACMODEL_SPHERE;
  case PrimitiveType::Cylinder:
    return pcl::SACMODEL_CYLINDER;
  case PrimitiveType::Cone:
    return pcl::SACMODEL_CONE;
  case PrimitiveType::Torus:
    return std::nullopt;
  }
  return std::nullopt;
}

pcl::ModelCoefficients
toModelCoefficients(const Primitive& primitive)
{
  pcl::ModelCoefficients mc;
  std::vector<float>& v = mc.values;
  struct Writer
  {
    std::vector<float>& v;
    void
    operator()(const Plane& s) const
    {
      append(v, s.normal);
      v.push_back(static_cast<float>(s.d));
    }
    void
    operator()(const Sphere& s) const
    {
      append(v, s.center);
      v.push_back(static_cast<float>(s.radius));
    }
    void
    operator()(const Cylinder& s) const
    {
      append(v, s.axis_point);
      append(v, s.axis_dir);
      v.push_back(static_cast<float>(s.radius));
    }
    void
    operator()(const Cone& s) const
    {
      append(v, s.apex);
      append(v, s.axis_dir);
      v.push_back(static_cast<float>(s.half_angle));
    }
    void
    operator()(const Torus& s) const
    {
      v.push_back(static_cast<float>(s.major_radius));
      v.push_back(static_cast<float>(s.minor_radius));
      append(v, s.center);
      append(v, s.axis_dir);
    }
  };
  std::visit(Writer{ v }, primitive);
  return mc;
}

std::optional<Primitive>
fromModelCoefficients(PrimitiveType type, const pcl::ModelCoefficients& coefficients,
                      std::string* error)
{
  const std::vector<float>& v = coefficients.values;
  const std::size_t expected = coefficientCount(type);
  if (v.size() != expected)
    return fail(error, std::string(toString(type)) + " needs " + std::to_string(expected) +
                           " coefficients, got " + std::to_string(v.size()));
  for (float x : v)
    if (!std::isfinite(x))
      return fail(error, "non-finite coefficient");
  switch (type) {
  case PrimitiveType::Plane: {
    Plane s;
    s.normal = vec3At(v, 0);
    const double len = s.normal.norm();
    if (!unitDirection(s.normal))
      return fail(error, "plane normal is zero");
    s.d = v[3] / len; // (a, b, c, d) and k (a, b, c, d) are the same plane
    return s;
  }
  case PrimitiveType::Sphere: {
    Sphere s;
    s.center = vec3At(v, 0);
    s.radius = v[3];
    if (!(s.radius > 0))
      return fail(error, "sphere radius must be positive");
    return s;
  }
  case PrimitiveType::Cylinder: {
    Cylinder s;
    s.axis_point = vec3At(v, 0);
    s.axis_dir = vec3At(v, 3);
    s.radius = v[6];
    if (!unitDirection(s.axis_dir))
      return fail(error, "cylinder axis is zero");
    if (!(s.radius > 0))
      return fail(error, "cylinder radius must be positive");
    return s;
  }
  case PrimitiveType::Cone: {
    Cone s;
    s.apex = vec3At(v, 0);
    s.axis_dir = vec3At(v, 3);
    s.half_angle = v[6];
    if (!unitDirection(s.axis_dir))
      return fail(error, "cone axis is zero");
    if (!(s.half_angle > 0 && s.half_angle < EIGEN_PI / 2))
      return fail(error, "cone half-angle must be in (0, pi/2) radians");
    return s;
  }
  case PrimitiveType::Torus: {
    Torus s;
    s.major_radius = v[0];
    s.minor_radius = v[1];
    s.center = vec3At(v, 2);
    s.axis_dir = vec3At(v, 5);
    if (!unitDirection(s.axis_dir))
      return fail(error, "torus axis is zero");
    if (!(s.major_radius > 0) || !(s.minor_radius > 0))
      return fail(error, "torus radii must be positive");
    return s;
  }
  }
  return fail(error, "unknown primitive type");
}

} // namespace hps
