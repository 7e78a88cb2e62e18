// The helpers the parts are written with: prisms, ring faces, holes and slots, frames.

#include <pcl_hierarchical_seg/generator/frame.h>
#include <pcl_hierarchical_seg/generator/part_builder.h>

#include <gtest/gtest.h>

namespace {
using namespace hps::generator;
using Eigen::Vector2d;
using Eigen::Vector3d;

const Frame kTilted =
    Frame::withZ(Vector3d(1, 2, 3), Vector3d(0.3, -0.4, 1), Vector3d(1, 0, 0));

TEST(GeneratorFrame, WithZBuildsARightHandedOrthonormalFrame)
{
  EXPECT_TRUE((kTilted.axes.transpose() * kTilted.axes).isIdentity(1e-12));
  EXPECT_NEAR(kTilted.axes.determinant(), 1, 1e-12);
  EXPECT_TRUE(kTilted.z().isApprox(Vector3d(0.3, -0.4, 1).normalized()));
  const Vector3d p(4, -1, 7);
  EXPECT_TRUE(kTilted.toWorld(kTilted.toLocal(p)).isApprox(p, 1e-12));
  EXPECT_TRUE(
      kTilted.movedTo(Vector3d(0, 0, 2)).origin.isApprox(kTilted.origin + 2 * kTilted.z()));
  EXPECT_THROW(Frame::withZ(Vector3d::Zero(), Vector3d::UnitZ(), Vector3d(0, 0, 3)),
               std::logic_error);
  EXPECT_THROW(Frame::fromAxes(Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitX(),
                               Vector3d::UnitZ()),
               std::logic_error);
  // Mirrored frames are allowed.
  EXPECT_NO_THROW(Frame::fromAxes(Vector3d::Zero(), -Vector3d::UnitX(), Vector3d::UnitY(),
                                  Vector3d::UnitZ()));
}

TEST(GeneratorPartBuilder, PrismFacesPointOutward)
{
  // A non-convex L profile: every side face's normal must point out of the polygon.
  const Polygon2d profile{ { Vector2d(0, 0), Vector2d(4, 0), Vector2d(4, 1), Vector2d(1, 1),
                             Vector2d(1, 3), Vector2d(0, 3) } };
  std::vector<SurfacePatch> patches;
  const std::size_t first = addPrism(patches, kTilted, profile, -1, 2,
                                     { "a", "b", "c", "d", "e", "f" }, "bottom", "top");
  ASSERT_EQ(first, 0u);
  ASSERT_EQ(patches.size(), 8u);
  double area = 0;
  for (std::size_t i = 0; i < 8; ++i)
    area += patchArea(patches[i].geometry);
  for (std::size_t i = 0; i < 6; ++i) {
    // The middle of side i; just outside it along its normal is outside the profile.
    const auto& face = std::get<PlanarFace>(patches[i].geometry);
    const double length = (profile.vertices[(i + 1) % 6] - profile.vertices[i]).norm();
    const Vector3d mid = face.frame.toWorld(Vector3d(length / 2, 0.5, 0));
    EXPECT_FALSE(insidePolygon(profile, kTilted.toLocal(mid + 1e-6 * face.frame.z()).head<2>()))
        << patches[i].role;
    EXPECT_TRUE(insidePolygon(profile, kTilted.toLocal(mid - 1e-6 * face.frame.z()).head<2>()))
        << patches[i].role;
  }
  EXPECT_NEAR(std::get<PlanarFace>(patches[6].geometry).frame.z().dot(kTilted.z()), -1, 1e-12);
  EXPECT_NEAR(std::get<PlanarFace>(patches[7].geometry).frame.z().dot(kTilted.z()), 1, 1e-12);
  // Sides: perimeter 14 times height 3; caps: 2 x 6.
  EXPECT_NEAR(area, 14 * 3 + 2 * 6, 1e-9);
  // The mirrored bottom cap still covers the profile.
  const auto& bottom = std::get<PlanarFace>(patches[6].geometry);
  EXPECT_TRUE(patchContains(bottom, kTilted.toWorld(Vector3d(0.5, 2.5, -1)), 1e-9));
  EXPECT_FALSE(patchContains(bottom, kTilted.toWorld(Vector3d(2, 2, -1)), 1e-9));
}

TEST(GeneratorPartBuilder, PrismRejectsClockwiseProfilesAndMissingRoles)
{
  std::vector<SurfacePatch> patches;
  Polygon2d cw = rectangle(0, 0, 1, 1);
  std::reverse(cw.vertices.begin(), cw.vertices.end());
  EXPECT_THROW(addPrism(patches, Frame(), cw, 0, 1, { "a", "b", "c", "d" }, "b", "t"),
               std::logic_error);
  EXPECT_THROW(addPrism(patches, Frame(), rectangle(0, 0, 1, 1), 0, 1, { "a" }, "b", "t"),
               std::logic_error);
}

TEST(GeneratorPartBuilder, HolesAndSlotsAreCutWhereTheirAxesPierceTheFace)
{
  SurfacePatch face = planarFace(kTilted, Region2d{ rectangle(-5, -5, 5, 5), {} }, "face");
  const Vector3d axis_point = kTilted.toWorld(Vector3d(2, 1, -7)); // below the face
  cutCircularHole(face, axis_point, kTilted.z(), 1);
  cutSlot(face, kTilted.toWorld(Vector3d(-3, -3, 4)), kTilted.toWorld(Vector3d(-1, -3, 4)),
          -kTilted.z(), 0.5);
  const auto& f = std::get<PlanarFace>(face.geometry);
  EXPECT_NEAR(patchArea(f), 100 - kPi - (0.25 * kPi + 2), 1e-9);
  EXPECT_FALSE(patchContains(f, kTilted.toWorld(Vector3d(2, 1, 0)), 1e-9));
  EXPECT_FALSE(patchContains(f, kTilted.toWorld(Vector3d(-2, -3, 0)), 1e-9));
  EXPECT_TRUE(patchContains(f, kTilted.toWorld(Vector3d(0, 3, 0)), 1e-9));
  // Oblique axes would cut ellipses: refused.
  EXPECT_THROW(cutCircularHole(face, axis_point, kTilted.z() + 0.1 * kTilted.x(), 1),
               std::logic_error);
  SurfacePatch band = cylinderBand(Frame(), 1, 0, 1, 1, "band");
  EXPECT_THROW(cutCircularHole(band, Vector3d::Zero(), Vector3d::UnitZ(), 0.1),
               std::logic_error);
}

TEST(GeneratorPartBuilder, RingFacesFaceTheWayTheySay)
{
  const SurfacePatch up = ringFace(kTilted, 2, 1, 3, true, "up");
  const SurfacePatch down = ringFace(kTilted, 2, 0, 3, false, "down");
  const auto& u = std::get<PlanarFace>(up.geometry);
  const auto& d = std::get<PlanarFace>(down.geometry);
  EXPECT_TRUE(u.frame.z().isApprox(kTilted.z()));
  EXPECT_TRUE(d.frame.z().isApprox(-kTilted.z()));
  EXPECT_TRUE(u.frame.origin.isApprox(kTilted.origin + 2 * kTilted.z()));
  EXPECT_NEAR(patchArea(u), 8 * kPi, 1e-12);
  EXPECT_NEAR(patchArea(d), 9 * kPi, 1e-12);
  EXPECT_TRUE((d.frame.axes.transpose() * d.frame.axes).isIdentity(1e-12));
}

TEST(GeneratorPartBuilder, SolidPredicates)
{
  EXPECT_DOUBLE_EQ(axialRadius(Vector3d(3, 4, 9)), 5);
  EXPECT_NEAR(distanceToLine(Vector3d(1, 1, 5), Vector3d::Zero(), Vector3d::UnitZ()),
              std::sqrt(2), 1e-12);
  EXPECT_TRUE(insideAlignedBox(Vector3d(0, 0, 0), Vector3d(-1, -1, -1), Vector3d(1, 1, 1)));
  EXPECT_FALSE(insideAlignedBox(Vector3d(0, 2, 0), Vector3d(-1, -1, -1), Vector3d(1, 1, 1)));
  EXPECT_DOUBLE_EQ(distanceToCentredBox(Vector3d(0.5, 0, 0), Vector3d(1, 1, 1)), 0);
  EXPECT_DOUBLE_EQ(distanceToCentredBox(Vector3d(4, 5, 0), Vector3d(1, 1, 1)), 5);
}

} // namespace
