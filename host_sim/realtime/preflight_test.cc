#include "realtime/preflight.h"

#include <gtest/gtest.h>

#include <vector>

#include "hal/testing/fake_can.h"
#include "protocol/frames.h"

namespace cdpr::realtime {
namespace {

// Winches answering on a fake bus: each sends a heartbeat (unless silent) and answers every parameter read from
// its own configuration through the firmware's GetParameter.
class FakeWinches {
 public:
  FakeWinches(hal::testing::FakeCan& can, std::vector<winch::WinchConfig> configs, int silent_node = 0)
      : can_(can), configs_(std::move(configs)), silent_node_(silent_node) {}

  void Serve() {
    for (std::size_t i = 0; i < configs_.size(); ++i) {
      const int node = static_cast<int>(i) + 1;
      if (node == silent_node_) continue;
      protocol::WinchHeartbeat hb;
      hb.state = protocol::WinchState::kPreOperational;
      hal::CanFrame frame;
      ASSERT_EQ(protocol::Encode(hb, static_cast<std::uint8_t>(node), frame), hal::Status::kOk);
      ASSERT_TRUE(can_.InjectReceive(frame));
    }
    hal::CanFrame sent;
    while (can_.sent().Pop(sent)) {
      protocol::ParameterRequest request;
      std::uint8_t node = 0;
      if (protocol::Decode(sent, request, node) != hal::Status::kOk) continue;
      protocol::ParameterResponse response;
      response.command = request.command;
      response.sequence = request.sequence;
      response.key = request.key;
      response.status = winch::GetParameter(configs_[node - 1u], request.key, response.value);
      hal::CanFrame frame;
      ASSERT_EQ(protocol::Encode(response, node, frame), hal::Status::kOk);
      ASSERT_TRUE(can_.InjectReceive(frame));
    }
  }

 private:
  hal::testing::FakeCan& can_;
  std::vector<winch::WinchConfig> configs_;
  int silent_node_;
};

std::vector<winch::WinchConfig> Configs(int n) {
  std::vector<winch::WinchConfig> configs(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) configs[static_cast<std::size_t>(i)].node_id = static_cast<std::uint8_t>(i + 1);
  return configs;
}

PreflightResult RunAgainst(hal::testing::FakeCan& can, FakeWinches& winches,
                           const std::vector<winch::WinchConfig>& expected) {
  std::int64_t now = 0;
  return RunPreflight(
      can, expected, PreflightOptions{}, [&] { return now; },
      [&](std::int64_t until) {
        now = until;
        winches.Serve();
      });
}

TEST(PreflightTest, MatchingWinchesPassWithEveryParameterCompared) {
  hal::testing::FakeCan can;
  FakeWinches winches(can, Configs(4));
  const PreflightResult r = RunAgainst(can, winches, Configs(4));
  std::size_t table = 0;
  (void)winch::ParameterTable(table);
  EXPECT_TRUE(r.ok) << r.Describe();
  EXPECT_EQ(r.parameters_compared, 4 * static_cast<int>(table - 1));  // all but length_at_zero_count_m
}

TEST(PreflightTest, AMismatchNamesTheWinchTheParameterAndBothValues) {
  hal::testing::FakeCan can;
  std::vector<winch::WinchConfig> actual = Configs(4);
  actual[2].drum_radius_m = 0.125f;
  FakeWinches winches(can, actual);
  std::vector<winch::WinchConfig> expected = Configs(4);
  expected[2].drum_radius_m = 0.25f;
  const PreflightResult r = RunAgainst(can, winches, expected);
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.mismatches.size(), 1u);
  EXPECT_EQ(r.mismatches[0], "winch 3 drum_radius_m: winch has 0.125, robot file and scenario give 0.25");
}

TEST(PreflightTest, AMissingWinchIsNamed) {
  hal::testing::FakeCan can;
  FakeWinches winches(can, Configs(4), /*silent_node=*/2);
  const PreflightResult r = RunAgainst(can, winches, Configs(4));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.missing_nodes, std::vector<int>{2});
  EXPECT_NE(r.Describe().find("winch 2: not present"), std::string::npos);
}

}  // namespace
}  // namespace cdpr::realtime
