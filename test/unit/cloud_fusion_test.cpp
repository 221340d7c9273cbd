// fuseClouds: order, dropped NaN points, the point limit, and that a fused height grid is the
// cell-wise maximum of the views' grids (hand-computed cells).
#include "haf_grasp/io/cloud_fusion.hpp"

#include "haf_grasp/core/height_grid.hpp"

#include <gtest/gtest.h>

#include <limits>

using namespace haf_grasp;

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud cloudOf(std::initializer_list<pcl::PointXYZ> points) {
  Cloud c;
  for (const auto& p : points) c.push_back(p);
  return c;
}

const float kNan = std::numeric_limits<float>::quiet_NaN();

}  // namespace

TEST(CloudFusion, KeepsFinitePointsInInputOrder) {
  Cloud a = cloudOf({{1, 2, 3}, {kNan, kNan, kNan}, {4, 5, 6}});
  a.width = 3;
  a.height = 1;
  const Cloud b = cloudOf({{7, 8, 9}, {0, kNan, 1}});
  const CloudFusionResult r = fuseClouds({&a, &b});
  ASSERT_EQ(CloudFusionStatus::kOk, r.status);
  EXPECT_EQ(5u, r.points);  // counted with the NaN ones
  ASSERT_EQ(3u, r.cloud.size());
  EXPECT_EQ(1.0f, r.cloud[0].x);
  EXPECT_EQ(4.0f, r.cloud[1].x);
  EXPECT_EQ(7.0f, r.cloud[2].x);
  EXPECT_EQ(9.0f, r.cloud[2].z);
  EXPECT_EQ(3u, r.cloud.width);
  EXPECT_EQ(1u, r.cloud.height);
  EXPECT_TRUE(r.cloud.is_dense);
}

TEST(CloudFusion, OrganisedInputGivesUnorganisedOutput) {
  Cloud organised(2, 2, pcl::PointXYZ(0.5f, 0.5f, 0.5f));
  ASSERT_TRUE(organised.isOrganized());
  const CloudFusionResult r = fuseClouds({&organised});
  ASSERT_EQ(CloudFusionStatus::kOk, r.status);
  EXPECT_EQ(4u, r.cloud.size());
  EXPECT_FALSE(r.cloud.isOrganized());
}

TEST(CloudFusion, NoInputsGiveAnEmptyCloud) {
  const CloudFusionResult r = fuseClouds({});
  EXPECT_EQ(CloudFusionStatus::kOk, r.status);
  EXPECT_TRUE(r.cloud.empty());
  EXPECT_EQ(0u, r.points);
}

TEST(CloudFusion, LimitCountsEveryPointAndNamesTheInputThatPassesIt) {
  const Cloud three = cloudOf({{0, 0, 0}, {kNan, 0, 0}, {0, 0, 1}});
  const Cloud two = cloudOf({{1, 1, 1}, {2, 2, 2}});
  CloudFusionParameters p;
  p.max_points = 5;
  const CloudFusionResult at_limit = fuseClouds({&three, &two}, p);
  ASSERT_EQ(CloudFusionStatus::kOk, at_limit.status);
  EXPECT_EQ(4u, at_limit.cloud.size());

  const CloudFusionResult over = fuseClouds({&two, &three, &two, &two}, p);
  ASSERT_EQ(CloudFusionStatus::kTooManyPoints, over.status);
  EXPECT_EQ(2u, over.first_over_limit);  // running total 2, 5 (= the limit, fine), 7 > 5
  EXPECT_EQ(7u, over.points);
  EXPECT_TRUE(over.cloud.empty());
}

TEST(CloudFusion, DefaultLimitIsTheSingleCloudLimit) {
  EXPECT_EQ(kMaxCloudPoints, CloudFusionParameters().max_points);
}

TEST(CloudFusion, FusedHeightGridIsTheCellWiseMaximumOfTheViews) {
  // Two views of a 2 x 1 cell strip (cells 1 cm): view a sees cell 0 at 0.10 m and cell 1 at
  // 0.02 m (a low point on a side face), view b sees cell 1's top at 0.07 m. Fused: 0.10, 0.07.
  const Cloud a = cloudOf({{0.005f, 0.005f, 0.10f}, {0.015f, 0.005f, 0.02f}});
  const Cloud b = cloudOf({{0.015f, 0.005f, 0.07f}});
  const CloudFusionResult r = fuseClouds({&a, &b});
  ASSERT_EQ(CloudFusionStatus::kOk, r.status);
  HeightGrid g(1, 2, 0.0, 0.0, HeightGrid::Parameters{});
  for (const auto& p : r.cloud) g.addPoint(p.x, p.y, p.z);
  g.finalize();
  EXPECT_FLOAT_EQ(0.10f, g.at(0, 0));
  EXPECT_FLOAT_EQ(0.07f, g.at(0, 1));
}
