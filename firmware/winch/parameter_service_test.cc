// ParameterService alone on RAM parameter storage: what Load takes from storage and names, and each request's
// answer under each access the controller can grant (refused, written, repaired, committed).
#include "winch/parameter_service.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "hal/testing/fake_parameter_storage.h"
#include "winch/config.h"

namespace cdpr::winch {
namespace {

using protocol::ParameterCommand;

// A medium whose every read fails (a flash that lost its contents' integrity).
class UnreadableStorage final : public hal::ParameterStorage {
  hal::Status DoRead(std::uint16_t, float&) const override { return hal::Status::kDataLoss; }
  hal::Status DoWrite(std::uint16_t, float) override { return hal::Status::kOk; }
  hal::Status DoCommit() override { return hal::Status::kOk; }
};

protocol::ParameterRequest Request(ParameterCommand command, ParameterKey key, float value = 0.0f) {
  protocol::ParameterRequest r;
  r.command = command;
  r.key = key;
  r.value = value;
  r.sequence = 7;
  return r;
}

ParameterAccess Writable(bool repairing = false) {
  ParameterAccess access;
  access.write = ParameterStatus::kOk;
  access.repairing = repairing;
  access.commit = true;
  return access;
}

class ParameterServiceTest : public ::testing::Test {
 protected:
  protocol::ParameterResponse Handle(const protocol::ParameterRequest& request, const ParameterAccess& access) {
    return service_.Handle(request, access, config_, changed_);
  }
  bool Stored(ParameterKey key, float& value) const {
    return storage_.Read(static_cast<std::uint16_t>(key), value) == hal::Status::kOk;
  }

  hal::testing::FakeParameterStorage<> storage_;
  ParameterService service_{storage_};
  WinchConfig config_;
  bool changed_ = true;
};

TEST_F(ParameterServiceTest, LoadTakesStoredValuesAndKeepsTheDefaultsOfTheRest) {
  ASSERT_EQ(storage_.Write(static_cast<std::uint16_t>(ParameterKey::kDrumRadiusM), 0.1f), hal::Status::kOk);
  ASSERT_EQ(storage_.Write(static_cast<std::uint16_t>(ParameterKey::kModelOrder), 2.0f), hal::Status::kOk);
  ParameterKey bad = ParameterKey::kNone;
  ASSERT_TRUE(service_.Load(config_, bad));
  EXPECT_EQ(bad, ParameterKey::kNone);
  EXPECT_EQ(config_.drum_radius_m, 0.1f);
  EXPECT_EQ(config_.model_order, cable::SeriesOrder::kMassAndElastic);
  EXPECT_EQ(config_.tension_max_n, WinchConfig{}.tension_max_n);
}

TEST_F(ParameterServiceTest, LoadNamesAStoredValueATypedFieldCannotHold) {
  ASSERT_EQ(storage_.Write(static_cast<std::uint16_t>(ParameterKey::kModelOrder), 2.5f), hal::Status::kOk);
  ParameterKey bad = ParameterKey::kNone;
  ASSERT_TRUE(service_.Load(config_, bad));
  EXPECT_EQ(bad, ParameterKey::kModelOrder) << protocol::Name(bad);
  EXPECT_EQ(config_.model_order, WinchConfig{}.model_order);
}

TEST_F(ParameterServiceTest, LoadFromAnUnreadableMediumIsNotTrusted) {
  UnreadableStorage unreadable;
  ParameterService service(unreadable);
  ParameterKey bad = ParameterKey::kNone;
  EXPECT_FALSE(service.Load(config_, bad));
}

TEST_F(ParameterServiceTest, ReadAnswersTheValueInForceWhateverTheAccess) {
  const protocol::ParameterResponse r = Handle(Request(ParameterCommand::kRead, ParameterKey::kTensionMaxN), {});
  EXPECT_EQ(r.status, ParameterStatus::kOk);
  EXPECT_EQ(r.value, 5000.0f);
  EXPECT_EQ(r.key, ParameterKey::kTensionMaxN);
  EXPECT_EQ(r.command, ParameterCommand::kRead);
  EXPECT_EQ(r.sequence, 7);
  EXPECT_FALSE(changed_);
}

TEST_F(ParameterServiceTest, AWriteTheStateRefusesAnswersTheRefusalAndChangesNothing) {
  ParameterAccess access;
  access.write = ParameterStatus::kModelInvalid;
  const protocol::ParameterResponse r =
      Handle(Request(ParameterCommand::kWrite, ParameterKey::kTensionMaxN, 4000.0f), access);
  EXPECT_EQ(r.status, ParameterStatus::kModelInvalid);
  EXPECT_TRUE(std::isnan(r.value));
  EXPECT_FALSE(changed_);
  EXPECT_EQ(config_.tension_max_n, 5000.0f);
  float stored = 0.0f;
  EXPECT_FALSE(Stored(ParameterKey::kTensionMaxN, stored));
}

TEST_F(ParameterServiceTest, AnAllowedWriteIsTakenStagedAndAnswered) {
  const protocol::ParameterResponse r =
      Handle(Request(ParameterCommand::kWrite, ParameterKey::kTensionMaxN, 4000.0f), Writable());
  EXPECT_EQ(r.status, ParameterStatus::kOk);
  EXPECT_EQ(r.value, 4000.0f);
  EXPECT_TRUE(changed_);
  EXPECT_EQ(config_.tension_max_n, 4000.0f);
  float stored = 0.0f;
  ASSERT_TRUE(Stored(ParameterKey::kTensionMaxN, stored));
  EXPECT_EQ(stored, 4000.0f);
  EXPECT_EQ(storage_.commit_count(), 0u);
}

TEST_F(ParameterServiceTest, AnOutOfRangeWriteAnswersTheOldValue) {
  const protocol::ParameterResponse r =
      Handle(Request(ParameterCommand::kWrite, ParameterKey::kTensionMaxN, 2e6f), Writable());
  EXPECT_EQ(r.status, ParameterStatus::kOutOfRange);
  EXPECT_EQ(r.value, 5000.0f);
  EXPECT_FALSE(changed_);
  float stored = 0.0f;
  EXPECT_FALSE(Stored(ParameterKey::kTensionMaxN, stored));
}

TEST_F(ParameterServiceTest, AnUnknownKeyIsNamedAsSuch) {
  const auto unknown = static_cast<ParameterKey>(0xFE);
  EXPECT_EQ(Handle(Request(ParameterCommand::kWrite, unknown, 1.0f), Writable()).status, ParameterStatus::kUnknownKey);
  EXPECT_EQ(Handle(Request(ParameterCommand::kRead, unknown), Writable()).status, ParameterStatus::kUnknownKey);
}

// Tension min above max breaks a relation: refused in normal use, taken while repairing (the reset checks).
TEST_F(ParameterServiceTest, ARelationIsCheckedUnlessRepairing) {
  const auto write = Request(ParameterCommand::kWrite, ParameterKey::kTensionMinN, 6000.0f);
  EXPECT_EQ(Handle(write, Writable(/*repairing=*/false)).status, ParameterStatus::kInconsistent);
  EXPECT_EQ(config_.tension_min_n, 100.0f);
  EXPECT_EQ(Handle(write, Writable(/*repairing=*/true)).status, ParameterStatus::kOk);
  EXPECT_EQ(config_.tension_min_n, 6000.0f);
  // Repairing still checks the value's own range.
  EXPECT_EQ(Handle(Request(ParameterCommand::kWrite, ParameterKey::kTensionMinN, -1.0f), Writable(true)).status,
            ParameterStatus::kOutOfRange);
}

TEST_F(ParameterServiceTest, AWriteTheMediumRefusesIsAStorageErrorAndNotTaken) {
  hal::testing::FakeParameterStorage<1> small;
  ParameterService service(small);
  ASSERT_EQ(small.Write(static_cast<std::uint16_t>(ParameterKey::kDrumRadiusM), 0.1f), hal::Status::kOk);
  const protocol::ParameterResponse r = service.Handle(
      Request(ParameterCommand::kWrite, ParameterKey::kTensionMaxN, 4000.0f), Writable(), config_, changed_);
  EXPECT_EQ(r.status, ParameterStatus::kStorageError);
  EXPECT_EQ(r.value, 5000.0f);
  EXPECT_FALSE(changed_);
  EXPECT_EQ(config_.tension_max_n, 5000.0f);
}

TEST_F(ParameterServiceTest, CommitOnlyWhereAllowedAndAFailedOneIsAStorageError) {
  ParameterAccess no_commit = Writable();
  no_commit.commit = false;
  EXPECT_EQ(Handle(Request(ParameterCommand::kCommit, ParameterKey::kNone), no_commit).status,
            ParameterStatus::kWrongState);
  EXPECT_EQ(storage_.commit_count(), 0u);
  EXPECT_EQ(Handle(Request(ParameterCommand::kCommit, ParameterKey::kNone), Writable()).status, ParameterStatus::kOk);
  EXPECT_EQ(storage_.commit_count(), 1u);
  storage_.SetCommitResult(hal::Status::kDataLoss);
  EXPECT_EQ(Handle(Request(ParameterCommand::kCommit, ParameterKey::kNone), Writable()).status,
            ParameterStatus::kStorageError);
  EXPECT_EQ(storage_.commit_count(), 1u);
}

TEST_F(ParameterServiceTest, AnUnknownCommandIsABadCommand) {
  EXPECT_EQ(Handle(Request(ParameterCommand::kNone, ParameterKey::kTensionMaxN), Writable()).status,
            ParameterStatus::kBadCommand);
  EXPECT_FALSE(changed_);
}

}  // namespace
}  // namespace cdpr::winch
