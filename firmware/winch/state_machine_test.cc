#include "winch/state_machine.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace cdpr::winch {
namespace {

// The cells of a markdown table row, trimmed ("| a | b |" -> {"a", "b"}).
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line.substr(1));
  std::string cell;
  while (std::getline(in, cell, '|')) {
    const auto first = cell.find_first_not_of(' ');
    const auto last = cell.find_last_not_of(' ');
    cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
  }
  return cells;
}

// A cell names its target state first ("operational (needs ...)"); "-" is no transition.
WinchState TargetOf(const std::string& cell) {
  const std::string word = cell.substr(0, cell.find(' '));
  if (word == "boot") return WinchState::kBoot;
  if (word == "pre-operational") return WinchState::kPreOperational;
  if (word == "operational") return WinchState::kOperational;
  if (word == "hold") return WinchState::kHold;
  if (word == "fault") return WinchState::kFault;
  EXPECT_EQ(word, "-") << "cell '" << cell << "'";
  return kNoTransition;
}

TEST(WinchStateTable, DocumentationShowsTheFirmwaresTable) {
  std::ifstream doc(CDPR_WINCH_FIRMWARE_DOC);
  ASSERT_TRUE(doc) << "cannot read " << CDPR_WINCH_FIRMWARE_DOC;
  const char* const rows[kWinchStateCount] = {"boot", "pre-operational", "operational", "hold", "fault"};
  bool header_seen = false;
  std::size_t rows_seen = 0;
  std::string line;
  while (std::getline(doc, line)) {
    if (line.rfind("| from \\ event |", 0) == 0) {
      header_seen = true;
      const std::vector<std::string> header = Cells(line);
      ASSERT_EQ(header.size(), kStateEventCount + 1);
      EXPECT_EQ(header[1], "EnterOperational");
      EXPECT_EQ(header[5], "ResetNode");
      EXPECT_EQ(header[7], "fault");
      EXPECT_EQ(header[8], "booted");
      continue;
    }
    if (!header_seen || line.rfind("|---", 0) == 0) continue;
    if (line.empty() || line[0] != '|') break;
    const std::vector<std::string> cells = Cells(line);
    ASSERT_LT(rows_seen, kWinchStateCount);
    ASSERT_EQ(cells.size(), kStateEventCount + 1) << line;
    EXPECT_EQ(cells[0], rows[rows_seen]);
    const auto from = static_cast<WinchState>(rows_seen);
    for (std::size_t e = 0; e < kStateEventCount; ++e) {
      EXPECT_EQ(TargetOf(cells[e + 1]), NextState(from, static_cast<StateEvent>(e)))
          << "from " << rows[rows_seen] << ", event column " << e + 1;
    }
    ++rows_seen;
  }
  EXPECT_TRUE(header_seen) << "no '| from \\ event |' table in the doc";
  EXPECT_EQ(rows_seen, kWinchStateCount);
}

TEST(WinchStateTable, CommandsMapToTheirEventsAndUnknownOnesToNone) {
  StateEvent e = StateEvent::kFault;
  EXPECT_FALSE(EventOf(StateCommandCode::kNone, e));
  EXPECT_FALSE(EventOf(static_cast<StateCommandCode>(7), e));
  ASSERT_TRUE(EventOf(StateCommandCode::kEnterOperational, e));
  EXPECT_EQ(e, StateEvent::kEnterOperational);
  ASSERT_TRUE(EventOf(StateCommandCode::kEnterPreOperational, e));
  EXPECT_EQ(e, StateEvent::kEnterPreOperational);
  ASSERT_TRUE(EventOf(StateCommandCode::kHold, e));
  EXPECT_EQ(e, StateEvent::kHold);
  e = StateEvent::kFault;
  ASSERT_TRUE(EventOf(StateCommandCode::kSettleAndHold, e));  // the same transition, after a settle
  EXPECT_EQ(e, StateEvent::kHold);
  ASSERT_TRUE(EventOf(StateCommandCode::kResetFault, e));
  EXPECT_EQ(e, StateEvent::kResetFault);
  ASSERT_TRUE(EventOf(StateCommandCode::kResetNode, e));
  EXPECT_EQ(e, StateEvent::kResetNode);
  EXPECT_FALSE(EventOf(static_cast<StateCommandCode>(0xFF), e));
  EXPECT_EQ(EventOf(FaultCode::kSetpointTimeout), StateEvent::kHoldFault);
  EXPECT_EQ(EventOf(FaultCode::kDriveFault), StateEvent::kFault);
}

TEST(WinchStateTable, OutOfRangeStatesAndEventsLeadNowhere) {
  EXPECT_EQ(NextState(static_cast<WinchState>(5), StateEvent::kFault), kNoTransition);
  EXPECT_EQ(NextState(WinchState::kOperational, static_cast<StateEvent>(kStateEventCount)), kNoTransition);
}

}  // namespace
}  // namespace cdpr::winch
