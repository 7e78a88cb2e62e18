// Tests of the ModelCoefficients conversions (primitive_coefficients.h): round trips, the
// validation of bad coefficients, and agreement with PCL's own sample-consensus models, which
// proves the layouts are PCL's.
#include <pcl_hierarchical_seg/primitive_coefficients.h>

#include <pcl/point_types.h>
#include <pcl/sample_consensus/sac_model_cone.h>
#include <pcl/sample_consensus/sac_model_cylinder.h>
#include <pcl/sample_consensus/sac_model_plane.h>
#include <pcl/sample_consensus/sac_model_sphere.h>

#include <gtest/gtest.h>

#include <random>

namespace {
const Eigen::Vector3d kAxis = Eigen::Vector3d(1, 2, 2) / 3.0;

std::vector<hps::Primitive>
examples()
{
  return { hps::Plane{ kAxis, -1.5 }, hps::Sphere{ Eigen::Vector3d(1, -2, 3), 0.75 },
           hps::Cylinder{ Eigen::Vector3d(0.5, 0, 1), kAxis, 0.3 },
           hps::Cone{ Eigen::Vector3d(-1, 1, 0), kAxis, 0.4 },
           hps::Torus{ Eigen::Vector3d(2, 2, -1), kAxis, 1.5, 0.25 } };
}

/// Random points near the primitive (and around the axis), with unit normals for PCL.
pcl::PointCloud<pcl::PointNormal>::Ptr
pointsAround(const hps::Primitive& p, std::mt19937& rng)
{
  std::uniform_real_distribution<float> u(-2.f, 2.f);
  pcl::PointCloud<pcl::PointNormal>::Ptr cloud(new pcl::PointCloud<pcl::PointNormal>);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d q =
        hps::project(p, Eigen::Vector3d(u(rng), u(rng), u(rng)) + Eigen::Vector3d(0, 0, 0));
    const Eigen::Vector3d x = q + 0.05 * hps::normalAt(p, q) * u(rng);
    pcl::PointNormal pt;
    pt.getVector3fMap() = x.cast<float>();
    pt.getNormalVector3fMap() = hps::normalAt(p, x).cast<float>();
    cloud->push_back(pt);
  }
  return cloud;
}
} // namespace

TEST(PrimitiveCoefficients, RoundTripEveryType)
{
  for (const hps::Primitive& p : examples()) {
    const hps::PrimitiveType type = hps::typeOf(p);
    const pcl::ModelCoefficients mc = hps::toModelCoefficients(p);
    ASSERT_EQ(mc.values.size(), hps::coefficientCount(type)) << hps::toString(type);
    std::string error;
    const auto back = hps::fromModelCoefficients(type, mc, &error);
    ASSERT_TRUE(back.has_value()) << error;
    EXPECT_EQ(hps::typeOf(*back), type);
    for (const Eigen::Vector3d& q : { Eigen::Vector3d(0.3, 0.1, -2), Eigen::Vector3d(3, 1, 1) })
      EXPECT_NEAR(hps::distance(*back, q), hps::distance(p, q), 1e-6) << hps::toString(type);
  }
  // The torus uses PCL 1.15's layout: radii first.
  const auto torus =
      hps::toModelCoefficients(hps::Torus{ Eigen::Vector3d(1, 2, 3), kAxis, 5, 1 });
  EXPECT_FLOAT_EQ(torus.values[0], 5.f);
  EXPECT_FLOAT_EQ(torus.values[1], 1.f);
  EXPECT_FLOAT_EQ(torus.values[2], 1.f);
  EXPECT_FALSE(hps::sacModelOf(hps::PrimitiveType::Torus).has_value());
  EXPECT_EQ(hps::sacModelOf(hps::PrimitiveType::Cone), pcl::SACMODEL_CONE);
}

TEST(PrimitiveCoefficients, RejectsBadCoefficientsWithAReason)
{
  std::string error;
  pcl::ModelCoefficients mc;
  mc.values = { 1, 2, 3 };
  EXPECT_FALSE(hps::fromModelCoefficients(hps::PrimitiveType::Plane, mc, &error));
  EXPECT_NE(error.find("needs 4"), std::string::npos) << error;
  mc.values = { 0, 0, 0, 1 };
  EXPECT_FALSE(hps::fromModelCoefficients(hps::PrimitiveType::Plane, mc, &error));
  mc.values = { 0, 0, 0, -1 };
  EXPECT_FALSE(hps::fromModelCoefficients(hps::PrimitiveType::Sphere, mc, &error));
  mc.values = { 0, 0, 0, 0, 0, 1, 2.0f };
  EXPECT_FALSE(hps::fromModelCoefficients(hps::PrimitiveType::Cone, mc, &error));
  EXPECT_NE(error.find("half-angle"), std::string::npos) << error;
  mc.values = { 0, 0, std::numeric_limits<float>::quiet_NaN(), 0, 0, 1, 1 };
  EXPECT_FALSE(hps::fromModelCoefficients(hps::PrimitiveType::Cylinder, mc, &error));
  mc.values = { 1, 2, 0, 0, 0, 0, 0, 1 }; // spindle-free check is not the reader's job
  EXPECT_TRUE(hps::fromModelCoefficients(hps::PrimitiveType::Torus, mc, &error));
  mc.values = { 1, 2, 0, 0, 0, 0, 0, 1 };
  mc.values[1] = 0;
  EXPECT_FALSE(hps::fromModelCoefficients(hps::PrimitiveType::Torus, mc, &error));
  // A scaled plane equation is the same plane.
  mc.values = { 0, 0, 2, -4 };
  const auto plane = hps::fromModelCoefficients(hps::PrimitiveType::Plane, mc, &error);
  ASSERT_TRUE(plane);
  EXPECT_NEAR(hps::distance(*plane, Eigen::Vector3d(5, 5, 2)), 0, 1e-12);
}

TEST(PrimitiveCoefficients, DistancesAgreeWithPclSampleConsensusModels)
{
  std::mt19937 rng(5);
  for (const hps::Primitive& p : examples()) {
    const hps::PrimitiveType type = hps::typeOf(p);
    if (type == hps::PrimitiveType::Torus)
      continue;
    const auto cloud = pointsAround(p, rng);
    Eigen::VectorXf coefficients = Eigen::Map<const Eigen::VectorXf>(
        hps::toModelCoefficients(p).values.data(),
        static_cast<Eigen::Index>(hps::coefficientCount(type)));
    std::vector<double> pcl_distances;
    switch (type) {
    case hps::PrimitiveType::Plane:
      pcl::SampleConsensusModelPlane<pcl::PointNormal>(cloud).getDistancesToModel(
          coefficients, pcl_distances);
      break;
    case hps::PrimitiveType::Sphere:
      pcl::SampleConsensusModelSphere<pcl::PointNormal>(cloud).getDistancesToModel(
          coefficients, pcl_distances);
      break;
    case hps::PrimitiveType::Cylinder: {
      pcl::SampleConsensusModelCylinder<pcl::PointNormal, pcl::PointNormal> model(cloud);
      model.setInputNormals(cloud);
      model.setNormalDistanceWeight(0.0);
      model.getDistancesToModel(coefficients, pcl_distances);
      break;
    }
    case hps::PrimitiveType::Cone: {
      pcl::SampleConsensusModelCone<pcl::PointNormal, pcl::PointNormal> model(cloud);
      model.setInputNormals(cloud);
      model.setNormalDistanceWeight(0.0);
      model.getDistancesToModel(coefficients, pcl_distances);
      break;
    }
    default:
      break;
    }
    ASSERT_EQ(pcl_distances.size(), cloud->size()) << hps::toString(type);
    for (std::size_t i = 0; i < cloud->size(); ++i) {
      const Eigen::Vector3d x = (*cloud)[i].getVector3fMap().cast<double>();
      double ours = hps::distance(p, x);
      // PCL measures a cone's distance radially, |rho - |h| tan t| (a double cone); the exact
      // distance to the nappe in front of the apex is that times cos t.
      if (type == hps::PrimitiveType::Cone) {
        const hps::Cone& cone = std::get<hps::Cone>(p);
        if ((x - cone.apex).dot(cone.axis_dir) < 0.2)
          continue; // near or behind the apex the two measures differ by design
        ours /= std::cos(cone.half_angle);
      }
      EXPECT_NEAR(ours, pcl_distances[i], 2e-4) << hps::toString(type) << " point " << i;
    }
  }
}
