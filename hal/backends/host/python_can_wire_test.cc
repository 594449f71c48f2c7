// The expected datagrams were produced by Debian's python3-can 4.1.0 itself:
//   can.interfaces.udp_multicast.utils.pack_message(can.Message(timestamp=1.5, arbitration_id=0x123,
//       is_extended_id=False, data=[1, 2, 3])).hex()
#include "hal/host/python_can_wire.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace cdpr::hal::host {
namespace {

std::vector<std::uint8_t> FromHex(const std::string& hex) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2)
    out.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return out;
}

const char* kClassicHex =
    "8ba974696d657374616d70cb3ff8000000000000ae6172626974726174696f6e5f6964cd0123ae69735f657874656e6465645f6964c2af6973"
    "5f72656d6f74655f6672616d65c2ae69735f6572726f725f6672616d65c2a76368616e6e656cc0a3646c6303a464617461c403010203a56973"
    "5f6664c2ae626974726174655f737769746368c2b56572726f725f73746174655f696e64696361746f72c2";
// pack_message(can.Message(timestamp=0.0, arbitration_id=0x1ABCDEF0, is_extended_id=True, is_fd=True,
//     bitrate_switch=True, data=bytes(range(12))))
const char* kFdHex =
    "8ba974696d657374616d70cb0000000000000000ae6172626974726174696f6e5f6964ce1abcdef0ae69735f657874656e6465645f6964c3af"
    "69735f72656d6f74655f6672616d65c2ae69735f6572726f725f6672616d65c2a76368616e6e656cc0a3646c630ca464617461c40c00010203"
    "0405060708090a0ba569735f6664c3ae626974726174655f737769746368c3b56572726f725f73746174655f696e64696361746f72c2";

TEST(PythonCanWire, EncodesByteForByteLikePythonCan) {
  CanFrame f;
  f.id = 0x123;
  f.size = 3;
  f.data[0] = 1;
  f.data[1] = 2;
  f.data[2] = 3;
  std::uint8_t out[kMaxPythonCanDatagram];
  const std::size_t n = EncodePythonCan(f, 1.5, out);
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + n), FromHex(kClassicHex));
}

TEST(PythonCanWire, EncodesFdExtendedAndAWholeNumberTimestampAsFloat64) {
  CanFrame f;
  f.id = 0x1ABCDEF0;
  f.extended = true;
  f.fd = true;
  f.bitrate_switch = true;
  f.size = 12;
  for (int i = 0; i < 12; ++i) f.data[i] = static_cast<std::uint8_t>(i);
  std::uint8_t out[kMaxPythonCanDatagram];
  const std::size_t n = EncodePythonCan(f, 0.0, out);
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + n), FromHex(kFdHex));
}

TEST(PythonCanWire, DecodesPythonsDatagrams) {
  const auto bytes = FromHex(kFdHex);
  CanFrame f;
  double ts = -1.0;
  std::string why;
  ASSERT_TRUE(DecodePythonCan(bytes.data(), bytes.size(), f, ts, &why)) << why;
  EXPECT_EQ(f.id, 0x1ABCDEF0u);
  EXPECT_TRUE(f.extended);
  EXPECT_TRUE(f.fd);
  EXPECT_TRUE(f.bitrate_switch);
  EXPECT_FALSE(f.error_state_indicator);
  ASSERT_EQ(f.size, 12);
  EXPECT_EQ(f.data[11], 11);
  EXPECT_EQ(ts, 0.0);
}

TEST(PythonCanWire, RefusesWhatPythonCanRefuses) {
  CanFrame f;
  double ts = 0.0;
  std::string why;
  // msgpack.packb({'timestamp': 1.0, 'arbitration_id': 1, 'is_extended_id': False, 'data': 'ab', 'dlc': 2})
  const auto str_data = FromHex(
      "85a974696d657374616d70cb3ff0000000000000ae6172626974726174696f6e5f696401ae69735f657874656e6465645f6964c2a4646174"
      "61"
      "a26162a3646c6302");
  EXPECT_FALSE(DecodePythonCan(str_data.data(), str_data.size(), f, ts, &why));
  EXPECT_EQ(why, "data is not bin");

  auto bytes = FromHex(kClassicHex);
  bytes[bytes.size() - 2] = 'X';  // "error_state_indicatoX": an unknown key
  EXPECT_FALSE(DecodePythonCan(bytes.data(), bytes.size(), f, ts, &why));
  EXPECT_EQ(why, "unknown key");

  bytes = FromHex(kClassicHex);
  // dlc 3 -> 4 while data keeps 3 bytes: "a3646c63" then the value byte.
  const std::string hex(kClassicHex);
  bytes[hex.find("a3646c6303") / 2 + 4] = 4;
  EXPECT_FALSE(DecodePythonCan(bytes.data(), bytes.size(), f, ts, &why));
  EXPECT_EQ(why, "dlc != len(data)");

  bytes = FromHex(kClassicHex);
  bytes[hex.find("cd0123") / 2 + 1] = 0x08;  // standard id 0x823
  EXPECT_FALSE(DecodePythonCan(bytes.data(), bytes.size(), f, ts, &why));
  EXPECT_EQ(why, "standard id >= 0x800");

  EXPECT_FALSE(DecodePythonCan(bytes.data(), 10, f, ts, &why));  // truncated
}

TEST(PythonCanWire, RoundTripOfEverySize) {
  for (std::uint8_t size : {0, 1, 7, 8, 12, 16, 20, 24, 32, 48, 64}) {
    CanFrame f;
    f.id = 0x7FF;
    f.fd = size > 8;
    f.size = size;
    for (int i = 0; i < size; ++i) f.data[i] = static_cast<std::uint8_t>(0xF0 ^ i);
    std::uint8_t out[kMaxPythonCanDatagram];
    const std::size_t n = EncodePythonCan(f, 12345.678, out);
    CanFrame back;
    double ts = 0.0;
    ASSERT_TRUE(DecodePythonCan(out, n, back, ts)) << int(size);
    EXPECT_EQ(back.size, size);
    EXPECT_EQ(back.fd, f.fd);
    EXPECT_EQ(back.data, f.data);
    EXPECT_EQ(ts, 12345.678);
  }
}

// The smallest msgpack form of each integer, at the edges between forms (python-can's arbitration_id packed by
// msgpack-python): the datagrams of pack_message(can.Message(timestamp=0.0, arbitration_id=ID,
// is_extended_id=EXT, data=[])) differ from each other only in the id's bytes and the is_extended_id byte.
const char* kEmptyBefore = "8ba974696d657374616d70cb0000000000000000ae6172626974726174696f6e5f6964";
const char* kEmptyBetween = "ae69735f657874656e6465645f6964";
const char* kEmptyAfter =
    "af69735f72656d6f74655f6672616d65c2ae69735f6572726f725f6672616d65c2a76368616e6e656cc0a3646c6300a464617461c400a56973"
    "5f6664c2ae626974726174655f737769746368c2b56572726f725f73746174655f696e64696361746f72c2";

TEST(PythonCanWire, EachIdInTheSmallestIntegerFormLikeMsgpackPython) {
  const struct {
    std::uint32_t id;
    bool extended;
    const char* packed;  // msgpack.packb(id).hex()
  } cases[] = {{0x7F, false, "7f"},      {0x80, false, "cc80"},    {0xFF, false, "ccff"},
               {0x100, false, "cd0100"}, {0xFFFF, true, "cdffff"}, {0x10000, true, "ce00010000"}};
  for (const auto& c : cases) {
    CanFrame f;
    f.id = c.id;
    f.extended = c.extended;
    std::uint8_t out[kMaxPythonCanDatagram];
    const std::size_t n = EncodePythonCan(f, 0.0, out);
    const std::string hex =
        std::string(kEmptyBefore) + c.packed + kEmptyBetween + (c.extended ? "c3" : "c2") + kEmptyAfter;
    EXPECT_EQ(std::vector<std::uint8_t>(out, out + n), FromHex(hex)) << std::hex << c.id;
    CanFrame back;
    double ts = 1.0;
    ASSERT_TRUE(DecodePythonCan(out, n, back, ts)) << std::hex << c.id;
    EXPECT_EQ(back.id, c.id);
  }
}

// pack_message(can.Message(timestamp=2.0, arbitration_id=0x123, is_extended_id=False, is_remote_frame=True,
// dlc=4)): a remote frame has its dlc but no data bytes.
const char* kRemoteHex =
    "8ba974696d657374616d70cb4000000000000000ae6172626974726174696f6e5f6964cd0123ae69735f657874656e6465645f6964c2af6973"
    "5f72656d6f74655f6672616d65c3ae69735f6572726f725f6672616d65c2a76368616e6e656cc0a3646c6304a464617461c400a569735f66"
    "64c2ae626974726174655f737769746368c2b56572726f725f73746174655f696e64696361746f72c2";

TEST(PythonCanWire, RemoteFrameCarriesItsDlcAndNoData) {
  CanFrame f;
  f.id = 0x123;
  f.remote = true;
  f.size = 4;
  f.data[0] = 0xAA;  // not sent
  std::uint8_t out[kMaxPythonCanDatagram];
  const std::size_t n = EncodePythonCan(f, 2.0, out);
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + n), FromHex(kRemoteHex));
  const auto bytes = FromHex(kRemoteHex);
  CanFrame back;
  double ts = 0.0;
  std::string why;
  ASSERT_TRUE(DecodePythonCan(bytes.data(), bytes.size(), back, ts, &why)) << why;
  EXPECT_TRUE(back.remote);
  EXPECT_EQ(back.size, 4);
  EXPECT_EQ(back.id, 0x123u);
  EXPECT_EQ(ts, 2.0);
}

// Datagrams from msgpack.packb(dict, use_bin_type=True) with the integer forms python could send.
TEST(PythonCanWire, SignedAndLargeIntegersAreReadAsPythonWroteThem) {
  CanFrame f;
  double ts = 0.0;
  std::string why;
  // {'timestamp': -100, 'arbitration_id': 5, 'is_extended_id': False, 'data': b''}: int8 0xd0 0x9c
  auto bytes = FromHex(
      "84a974696d657374616d70d09cae6172626974726174696f6e5f696405ae69735f657874656e6465645f6964c2a46461"
      "7461c400");
  ASSERT_TRUE(DecodePythonCan(bytes.data(), bytes.size(), f, ts, &why)) << why;
  EXPECT_EQ(ts, -100.0);
  // timestamp -1: negative fixint 0xff
  bytes = FromHex(
      "84a974696d657374616d70ffae6172626974726174696f6e5f696405ae69735f657874656e6465645f6964c2a464617461c4"
      "00");
  ASSERT_TRUE(DecodePythonCan(bytes.data(), bytes.size(), f, ts, &why)) << why;
  EXPECT_EQ(ts, -1.0);
  // arbitration_id -1 (negative fixint): refused, not read as 255
  bytes = FromHex(
      "84a974696d657374616d70cb3ff0000000000000ae6172626974726174696f6e5f6964ffae69735f657874656e6465645f"
      "6964c2a464617461c400");
  EXPECT_FALSE(DecodePythonCan(bytes.data(), bytes.size(), f, ts, &why));
  EXPECT_EQ(why, "bad arbitration_id");
  // dlc 2**64 - 1 (uint64 0xcf): beyond int64, refused as such rather than wrapped to -1
  bytes = FromHex(
      "85a974696d657374616d70cb3ff0000000000000ae6172626974726174696f6e5f696405ae69735f657874656e6465645f"
      "6964c2a3646c63cfffffffffffffffffa464617461c400");
  EXPECT_FALSE(DecodePythonCan(bytes.data(), bytes.size(), f, ts, &why));
  EXPECT_EQ(why, "truncated or unsupported msgpack value");
}

// {'timestamp': 1.0, 'arbitration_id': 5, 'is_extended_id': False, 'channel': 'c' * 40, 'data': b'\x01'}: a
// channel name of 40 characters is a str8 (0xd9, one length byte).
TEST(PythonCanWire, LongChannelNameIsAStr8) {
  const auto bytes = FromHex(
      "85a974696d657374616d70cb3ff0000000000000ae6172626974726174696f6e5f696405ae69735f657874656e6465645f6964c2a7636861"
      "6e6e656cd92863636363636363636363636363636363636363636363636363636363636363636363636363636363a464617461c40101");
  CanFrame f;
  double ts = 0.0;
  std::string why;
  ASSERT_TRUE(DecodePythonCan(bytes.data(), bytes.size(), f, ts, &why)) << why;
  EXPECT_EQ(f.id, 5u);
  ASSERT_EQ(f.size, 1);
  EXPECT_EQ(f.data[0], 1);
}

}  // namespace
}  // namespace cdpr::hal::host
