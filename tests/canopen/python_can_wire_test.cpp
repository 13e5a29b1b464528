// The virtual bus wire format: the msgpack map of 11 keys byte for byte (hand-built and
// against python-can's own pack_message), decoding of malformed datagrams, and frames both
// ways between our transport and an independent python-can peer (Debian python3-can).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtr/canopen/bus_error.hpp"
#include "dtr/canopen/python_can_codec.hpp"
#include "dtr/canopen/udp_multicast_transport.hpp"
#include "dtr/testing/malloc_counter.hpp"

namespace dtr::canopen {
namespace {

constexpr const char* kPython = "/usr/bin/python3";

std::string hex(const std::uint8_t* p, std::size_t n) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    s += d[p[i] >> 4];
    s += d[p[i] & 15];
  }
  return s;
}

std::vector<std::uint8_t> encode(const CanFrame& f, double ts) {
  std::vector<std::uint8_t> buf(PythonCanCodec::kMaxDatagram);
  buf.resize(PythonCanCodec::encode(f, ts, buf.data(), buf.size()));
  return buf;
}

bool have_python_can() {
  static const bool have = [] {
    const std::string cmd = std::string(kPython) + " -c 'import can, msgpack' >/dev/null 2>&1";
    return std::system(cmd.c_str()) == 0;
  }();
  return have;
}

std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  while (fgets(buf, sizeof buf, p)) out += buf;
  pclose(p);
  return out;
}

// Test frames, the same as python_can_peer.py's messages().
struct Sample {
  CanFrame frame;
  double ts;
};
std::vector<Sample> samples() {
  std::vector<Sample> s;
  s.push_back({CanFrame::make(0x123, {1, 2, 3, 4, 5, 6, 7, 8}), 1700000000.123456});
  s.push_back({CanFrame::make(0x080, {}), 0.0});
  CanFrame ext = CanFrame::make(0, {0xAA});
  ext.id = 0x1ABCDEF0;
  ext.extended = true;
  s.push_back({ext, 12.5});
  CanFrame rtr;
  rtr.id = 0x701;
  rtr.remote = true;
  rtr.dlc = 1;
  s.push_back({rtr, 1.0});
  s.push_back({make_error_frame(kErrBusOff), 2.25});
  s.back().frame.data[1] = 0;  // python sends 8 zero bytes
  return s;
}

TEST(PythonCanWire, HandBuiltBytesOfASyncFrame) {
  // fixmap(11) = 0x8b; keys are fixstr (0xa0 | length); timestamp float 64 (0xcb + 8 bytes,
  // even for 0.0); arbitration_id 0x80 needs uint 8 (0xcc 0x80); booleans 0xc2/0xc3;
  // channel nil 0xc0; dlc fixint; data bin 8 (0xc4 len).
  std::vector<std::uint8_t> e;
  auto key = [&](const char* k) {
    e.push_back(static_cast<std::uint8_t>(0xa0 | std::strlen(k)));
    e.insert(e.end(), k, k + std::strlen(k));
  };
  e.push_back(0x8b);
  key("timestamp");
  e.push_back(0xcb);
  e.insert(e.end(), 8, 0x00);
  key("arbitration_id");
  e.push_back(0xcc);
  e.push_back(0x80);
  key("is_extended_id");
  e.push_back(0xc2);
  key("is_remote_frame");
  e.push_back(0xc2);
  key("is_error_frame");
  e.push_back(0xc2);
  key("channel");
  e.push_back(0xc0);
  key("dlc");
  e.push_back(0x00);
  key("data");
  e.push_back(0xc4);
  e.push_back(0x00);
  key("is_fd");
  e.push_back(0xc2);
  key("bitrate_switch");
  e.push_back(0xc2);
  key("error_state_indicator");
  e.push_back(0xc2);
  EXPECT_EQ(encode(CanFrame::make(0x080, {}), 0.0), e);
  // 1.5 s = 0x3FF8000000000000 big-endian; id 0x7FF = uint 16 (0xcd 0x07 0xff).
  const auto f = encode(CanFrame::make(0x7FF, {0xAB}), 1.5);
  EXPECT_EQ(hex(f.data() + 11, 9), "cb3ff8000000000000");
  EXPECT_EQ(hex(f.data() + 35, 3), "cd07ff");
  // id 0x7F: positive fixint.
  const auto g = encode(CanFrame::make(0x07F, {}), 1.5);
  EXPECT_EQ(hex(g.data() + 35, 2), "7fae");
}

TEST(PythonCanWire, SameBytesAsPythonCanPackMessage) {
  if (!have_python_can()) GTEST_SKIP() << "Debian python3-can / python3-msgpack not installed in " << kPython;
  const std::string out =
      run(std::string(kPython) + " " + DTR_SOURCE_DIR + "/tests/canopen/python_can_peer.py pack");
  std::vector<std::string> lines;
  std::size_t pos = 0;
  while (pos < out.size()) {
    const auto nl = out.find('\n', pos);
    lines.push_back(out.substr(pos, nl - pos));
    pos = nl == std::string::npos ? out.size() : nl + 1;
  }
  const auto s = samples();
  ASSERT_EQ(lines.size(), s.size()) << out;
  PythonCanCodec codec;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto ours = encode(s[i].frame, s[i].ts);
    EXPECT_EQ(hex(ours.data(), ours.size()), lines[i]) << "sample " << i;
    // And python's bytes decode to the same frame.
    std::vector<std::uint8_t> theirs;
    for (std::size_t k = 0; k + 1 < lines[i].size(); k += 2) {
      theirs.push_back(static_cast<std::uint8_t>(std::stoi(lines[i].substr(k, 2), nullptr, 16)));
    }
    CanFrame f;
    double ts = -1;
    ASSERT_EQ(codec.decode(theirs.data(), theirs.size(), f, ts), nullptr) << i;
    EXPECT_EQ(f, s[i].frame) << i;
    EXPECT_EQ(ts, s[i].ts) << i;
  }
}

TEST(PythonCanWire, RoundTripAndMalformedDatagrams) {
  PythonCanCodec codec;
  for (const Sample& s : samples()) {
    const auto d = encode(s.frame, s.ts);
    CanFrame f;
    double ts = 0;
    ASSERT_EQ(codec.decode(d.data(), d.size(), f, ts), nullptr);
    EXPECT_EQ(f, s.frame);
  }
  const auto good = encode(CanFrame::make(0x185, {1, 2, 3}), 3.0);
  CanFrame f;
  double ts = 0;
  EXPECT_STREQ(codec.decode(good.data(), good.size() - 3, f, ts), "truncated datagram");
  const std::uint8_t not_map[] = {0x93, 0x01, 0x02, 0x03};
  EXPECT_NE(codec.decode(not_map, sizeof not_map, f, ts), nullptr);
  const std::uint8_t junk[] = {0xc1, 0x00};
  EXPECT_STREQ(codec.decode(junk, sizeof junk, f, ts), "not msgpack");
  const std::uint8_t empty_map[] = {0x80};
  EXPECT_NE(codec.decode(empty_map, sizeof empty_map, f, ts), nullptr);
  // Nested values, CAN FD, data longer than 8 bytes, dlc mismatch.
  auto patched = [&](std::size_t at, std::vector<std::uint8_t> with) {
    std::vector<std::uint8_t> d = good;
    d.erase(d.begin() + static_cast<long>(at), d.begin() + static_cast<long>(at + 1));
    d.insert(d.begin() + static_cast<long>(at), with.begin(), with.end());
    return d;
  };
  // "channel" value (nil at a fixed offset): replace by a nested array.
  const std::size_t channel_at = std::string(good.begin(), good.end()).find("channel") + 7;
  auto nested = patched(channel_at, {0x91, 0x01});
  EXPECT_STREQ(codec.decode(nested.data(), nested.size(), f, ts), "nested array");
  // A channel given as a string (python-can allows it) is fine.
  auto named = patched(channel_at, {0xa4, 'c', 'a', 'n', '0'});
  EXPECT_EQ(codec.decode(named.data(), named.size(), f, ts), nullptr);
  const std::size_t fd_at = std::string(good.begin(), good.end()).find("is_fd") + 5;
  auto fd = good;
  fd[fd_at] = 0xc3;
  EXPECT_STREQ(codec.decode(fd.data(), fd.size(), f, ts), "CAN FD frame (not supported)");
  const std::size_t dlc_at = std::string(good.begin(), good.end()).find("dlc") + 3;
  auto dlc = good;
  dlc[dlc_at] = 0x05;
  EXPECT_STREQ(codec.decode(dlc.data(), dlc.size(), f, ts), "dlc does not match the data length");
  auto big = encode(CanFrame::make(0x185, {1, 2, 3, 4, 5, 6, 7, 8}), 3.0);
  const std::size_t data_at = std::string(big.begin(), big.end()).find("data") + 4;  // 0xc4
  ASSERT_EQ(big[data_at], 0xc4);
  big[data_at + 1] = 9;
  big.insert(big.begin() + static_cast<long>(data_at + 2), 0x09);
  EXPECT_STREQ(codec.decode(big.data(), big.size(), f, ts), "data longer than 8 bytes (CAN FD is not supported)");
  // Encoding refuses invalid frames.
  CanFrame bad = CanFrame::make(0x123, {});
  bad.id = 0x800;
  std::uint8_t buf[256];
  EXPECT_EQ(PythonCanCodec::encode(bad, 0, buf, sizeof buf), 0u);
  EXPECT_EQ(PythonCanCodec::encode(CanFrame::make(1, {}), 0, buf, 20), 0u) << "buffer too small";
}

TEST(PythonCanWire, DecodeAndEncodeAllocateNothing) {
  PythonCanCodec codec;
  const auto d = encode(CanFrame::make(0x185, {1, 2, 3, 4, 5, 6}), 3.0);
  std::uint8_t buf[256];
  CanFrame f;
  double ts = 0;
  ASSERT_EQ(codec.decode(d.data(), d.size(), f, ts), nullptr);  // warm
  dtr::testing::MallocCounter c;
  for (int i = 0; i < 1000; ++i) {
    (void)codec.decode(d.data(), d.size(), f, ts);
    (void)PythonCanCodec::encode(f, ts, buf, sizeof buf);
  }
  EXPECT_EQ(c.count(), 0u);
}

std::uint16_t test_port() { return static_cast<std::uint16_t>(20000 + (getpid() * 7) % 20000); }

TEST(UdpBus, TwoTransportsExchangeFramesAndCountMalformedDatagrams) {
  const std::uint16_t port = test_port();
  UdpMulticastTransport a("239.74.163.2", port);
  UdpMulticastTransport b("239.74.163.2", port);
  EXPECT_EQ(a.address(), "udp://239.74.163.2:" + std::to_string(port));
  ASSERT_EQ(a.send(CanFrame::make(0x205, {0x0F, 0, 1, 2, 3, 4})), TransportStatus::kOk);
  const std::uint8_t junk[] = {0x01, 0x02};
  ASSERT_TRUE(a.send_datagram(junk, sizeof junk));
  ASSERT_EQ(a.send(make_error_frame(kErrController, kCtrlRxPassive)), TransportStatus::kOk);
  std::vector<CanFrame> got;
  int malformed = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (got.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    CanFrame f;
    const TransportStatus st = b.receive(f);
    if (st == TransportStatus::kOk) got.push_back(f);
    if (st == TransportStatus::kMalformed) ++malformed;
    if (st == TransportStatus::kWouldBlock) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], CanFrame::make(0x205, {0x0F, 0, 1, 2, 3, 4}));
  EXPECT_TRUE(got[1].error);
  EXPECT_EQ(malformed, 1);
  EXPECT_EQ(b.counters().rx_malformed.load(), 1u);
  EXPECT_EQ(b.bus_state(), BusState::kErrorPassive) << "error frames update the bus state";
  EXPECT_GT(b.last_timestamp(), 1.6e9) << "python-can timestamp: wall clock seconds";
}

TEST(UdpBus, RefusesNonMulticastAddresses) {
  EXPECT_THROW(UdpMulticastTransport("127.0.0.1", 43113), TransportError);
  EXPECT_THROW(UdpMulticastTransport("not-an-ip", 43113), TransportError);
  try {
    UdpMulticastTransport t("10.0.0.1", 43113);
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("not a multicast group"), std::string::npos) << e.what();
  }
}

TEST(UdpBus, FramesBothWaysWithPythonCan) {
  if (!have_python_can()) GTEST_SKIP() << "Debian python3-can / python3-msgpack not installed in " << kPython;
  const std::uint16_t port = static_cast<std::uint16_t>(test_port() + 1);
  UdpMulticastTransport bus("239.74.163.2", port);
  const std::string cmd = std::string(kPython) + " " + DTR_SOURCE_DIR +
                          "/tests/canopen/python_can_peer.py exchange " + std::to_string(port);
  std::string python_out;
  std::atomic<bool> done{false};
  std::thread peer([&] {
    python_out = run(cmd);
    done = true;
  });
  // Wait for python's frame; answer with ours until python has printed and left.
  bool got = false;
  CanFrame from_python;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  CanFrame reply = CanFrame::make(0x321, {0x11, 0x22, 0x33});
  while (std::chrono::steady_clock::now() < deadline && !done) {
    CanFrame f;
    while (bus.receive(f) == TransportStatus::kOk) {
      if (f.id == 0x123) {
        got = true;
        from_python = f;
      }
    }
    if (got) {
      bus.send(reply);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  peer.join();
  ASSERT_TRUE(got) << "no frame from python-can";
  EXPECT_EQ(from_python, CanFrame::make(0x123, {0xDE, 0xAD, 0xBE, 0xEF, 0x01, 0x02, 0x03, 0x04}));
  // What python-can received, as the peer printed it (one JSON object).
  const nlohmann::json j = nlohmann::json::parse(python_out, nullptr, false);
  ASSERT_TRUE(j.is_object()) << python_out;
  EXPECT_EQ(j.value("id", -1), 0x321) << python_out;
  EXPECT_EQ(j.value("extended", true), false) << python_out;
  EXPECT_EQ(j.value("remote", true), false) << python_out;
  EXPECT_EQ(j.value("error", true), false) << python_out;
  EXPECT_EQ(j.value("dlc", -1), 3) << python_out;
  EXPECT_EQ(j.value("data", std::string()), "112233") << python_out;
}

}  // namespace
}  // namespace dtr::canopen
