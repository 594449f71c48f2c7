// The coordinator's parameter writes: one request frame per write, sent again only after its resend time,
// given up after three sends, and answered only by a response with its sequence, command and key.
#include "coordinator/parameter_writer.h"

#include <gtest/gtest.h>

#include "hal/testing/fake_can.h"

namespace cdpr::coordinator {
namespace {

using protocol::ParameterKey;

constexpr std::int64_t kResend = ParameterWriter<8>::kResendAfterNs;

protocol::ParameterRequest Sent(hal::testing::FakeCan& can, std::uint8_t* node) {
  hal::CanFrame frame;
  EXPECT_TRUE(can.sent().Pop(frame));
  protocol::AnyMessage m;
  EXPECT_EQ(protocol::DecodeAny(frame, m), hal::Status::kOk);
  EXPECT_EQ(m.kind, protocol::MessageKind::kParameterRequest);
  *node = m.node;
  return m.as.parameter_request;
}

TEST(ParameterWriter, AWriteIsSentOnceAndAgainOnlyAfterItsResendTime) {
  hal::testing::FakeCan can;
  ParameterWriter<8> writer;
  writer.Request(3, ParameterKey::kCableAxialStiffnessN, 3.0e5f);
  writer.Send(0, can);
  ASSERT_EQ(can.sent().size(), 1u);
  std::uint8_t node = 0;
  const protocol::ParameterRequest r = Sent(can, &node);
  EXPECT_EQ(node, 3);
  EXPECT_EQ(r.command, protocol::ParameterCommand::kWrite);
  EXPECT_EQ(r.key, ParameterKey::kCableAxialStiffnessN);
  EXPECT_EQ(r.value, 3.0e5f);
  writer.Send(kResend - 1, can);
  EXPECT_EQ(can.sent().size(), 0u);  // not yet
  writer.Send(kResend, can);
  EXPECT_EQ(can.sent().size(), 1u);  // exactly at the resend time
  EXPECT_TRUE(writer.write(3).pending);
}

TEST(ParameterWriter, AnUnansweredWriteIsGivenUpAfterThreeSends) {
  hal::testing::FakeCan can;
  ParameterWriter<8> writer;
  writer.Request(1, ParameterKey::kCableAxialStiffnessN, 1.0e5f);
  for (int k = 0; k < 5; ++k) writer.Send(k * kResend, can);
  EXPECT_EQ(can.sent().size(), 3u);
  EXPECT_FALSE(writer.write(1).pending);
  EXPECT_TRUE(writer.write(1).gave_up);
  EXPECT_FALSE(writer.write(1).answered);
}

TEST(ParameterWriter, OnlyTheMatchingResponseAnswersTheWrite) {
  hal::testing::FakeCan can;
  ParameterWriter<8> writer;
  writer.Request(2, ParameterKey::kCableAxialStiffnessN, 2.0e5f);
  writer.Send(0, can);
  std::uint8_t node = 0;
  const protocol::ParameterRequest sent = Sent(can, &node);
  protocol::ParameterResponse r;
  r.command = protocol::ParameterCommand::kWrite;
  r.key = ParameterKey::kCableAxialStiffnessN;
  r.sequence = static_cast<std::uint8_t>((sent.sequence + 1) & 0x0F);  // an older or newer request's
  r.status = protocol::ParameterStatus::kOk;
  r.value = 2.0e5f;
  writer.OnResponse(2, r);
  EXPECT_TRUE(writer.write(2).pending);
  r.sequence = sent.sequence;
  r.key = ParameterKey::kTensionMinN;  // another key's
  writer.OnResponse(2, r);
  EXPECT_TRUE(writer.write(2).pending);
  r.key = ParameterKey::kCableAxialStiffnessN;
  writer.OnResponse(3, r);  // another node's
  EXPECT_TRUE(writer.write(2).pending);
  r.status = protocol::ParameterStatus::kWrongState;
  writer.OnResponse(2, r);
  EXPECT_FALSE(writer.write(2).pending);
  EXPECT_TRUE(writer.write(2).answered);
  EXPECT_EQ(writer.write(2).status, protocol::ParameterStatus::kWrongState);
  EXPECT_EQ(writer.write(2).value_in_force, 2.0e5f);
  writer.Send(10 * kResend, can);
  EXPECT_EQ(can.sent().size(), 0u);  // answered: nothing more is sent
}

}  // namespace
}  // namespace cdpr::coordinator
