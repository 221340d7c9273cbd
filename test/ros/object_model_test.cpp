// Node tests of CalcGrasps' object_model (paper section 8.7, issue 15 point 5), run by
// test/ros/object_model.test in the multi_view_rostest executable: the lying cylinder of
// multi_view_scene.hpp seen from one side only, with and without its complete model.
#include "multi_view_scene.hpp"

namespace multi_view {
namespace {

CalcGraspsGoal oneSidedGoal() { return goalFor(message(viewCloud(0), viewFrame(0))); }

CalcGraspsGoal withModel() {
  CalcGraspsGoal g = oneSidedGoal();
  g.object_model = message(objectModelCloud(), kObjectFrame);  // at its pose, through tf
  return g;
}

TEST(ObjectModel, CompleteModelMovesTheGraspOntoTheObjectsAxis) {
  // Expected by hand: the camera (at -y, 0.20 m high, 0.60 m away) sees the top of the
  // cylinder (radius R = 3 cm) only up to R sin(e) = 0.23 R past its axis (e ~ 13 deg, the rays'
  // elevation at the top); the hidden far side reads as table. The seen top spans
  // [-R, 0.23 R] across the axis, centred (1 - 0.23) R / 2 = 1.2 cm toward the camera, and so
  // are the best grasps. With the complete model the top spans [-R, R], centred on the axis:
  // the grasp centres move onto the axis (y = 0.03 m). Checked on the best three grasps; the seen
  // side's are more than 5 mm toward the camera (how far, up to the 1.2 cm, is the classifier's
  // pick among the seen top's windows).
  const Outcome seen = run(oneSidedGoal());
  ASSERT_EQ(State::SUCCEEDED, seen.state.state_) << seen.result.message;
  const Outcome known = run(withModel());
  ASSERT_EQ(State::SUCCEEDED, known.state.state_) << known.result.message;
  EXPECT_NE(std::string::npos, known.result.message.find("2 clouds fused")) << known.result.message;
  const std::vector<double> dy_seen = axisOffsets(seen), dy_known = axisOffsets(known);
  for (std::size_t i = 0; i < dy_seen.size() && i < dy_known.size(); ++i) {
    std::cout << "[ offsets  ] grasp " << i << " across the axis: seen side only " << dy_seen[i]
              << " m, with object_model " << dy_known[i] << " m\n";
    EXPECT_LT(dy_seen[i], -0.005) << "grasp " << i << ", one side: toward the camera (-y)";
    EXPECT_LT(std::abs(dy_known[i]), kOnAxis) << "grasp " << i << ", with the model: on the axis";
  }
  // The model's top is the true top (2 R = 0.06 m), higher than the highest point seen.
  EXPECT_NEAR(2 * kRadius, best(known).center.z(), 0.001);
  EXPECT_LT(best(seen).center.z(), best(known).center.z());
}

TEST(ObjectModel, ModelAndSecondViewFuseTogether) {
  CalcGraspsGoal g = withModel();
  g.additional_clouds.push_back(message(viewCloud(1), viewFrame(1)));
  const Outcome o = run(g);
  ASSERT_EQ(State::SUCCEEDED, o.state.state_) << o.result.message;
  EXPECT_NE(std::string::npos, o.result.message.find("3 clouds fused")) << o.result.message;
  for (double dy : axisOffsets(o)) EXPECT_LT(std::abs(dy), kOnAxis);
}

TEST(ObjectModel, BadModelAborts) {
  CalcGraspsGoal unknown = withModel();
  unknown.object_model.header.frame_id = "haf_no_such_object";
  expectAborted(run(unknown), CalcGraspsResult::TF_ERROR, {"object_model", "haf_no_such_object"});
  CalcGraspsGoal truncated = withModel();
  truncated.object_model.data.pop_back();
  expectAborted(run(truncated), CalcGraspsResult::BAD_INPUT, {"object_model: ", "data size"});
}

}  // namespace
}  // namespace multi_view
