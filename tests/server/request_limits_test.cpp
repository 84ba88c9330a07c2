// Issue 12, item 4: a submission's lists are held to the server's limits
// while the body is parsed, and no body's document grows past its values
// limit, so a refused body never costs the memory of its whole DOM. The peak
// is measured in a fresh child process (VmHWM of /proc/self/status).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <string>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/json_sweep.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/server/codec/study_documents.hpp"
#include "floatarm/server/codec/sweep_documents.hpp"

namespace floatarm::server::codec {
namespace {

using core::SpecError;

constexpr std::uint64_t kServerPoints = 100000;  // the service's default max_sweep_points

SpecError refusal(const std::function<void()>& decode) {
  try {
    decode();
  } catch (const SpecError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted";
  return SpecError("<accepted>", "");
}

// {"axes": {"targets": [[x, 1], ...]}}: 1e6 targets are 6 MB, as in the issue.
std::string target_sweep(std::size_t targets) {
  std::string text = R"({"base": {"movement_time_s": 4}, "axes": {"targets": [)";
  text.reserve(text.size() + 7 * targets + 8);
  for (std::size_t i = 0; i < targets; ++i) {
    text += i == 0 ? "[" : ",[";
    text += std::to_string(i % 10);
    text += ",1]";
  }
  text += "]}}";
  return text;
}

TEST(RequestLimits, AnAxisListOverTheServersPointsIsRefusedNamingIt) {
  const SpecError e = refusal([] { decode_sweep_submission(target_sweep(kServerPoints + 1), kServerPoints); });
  EXPECT_EQ(e.field(), "axes.targets");
  EXPECT_EQ(e.kind(), SpecError::Kind::OverLimit);
  EXPECT_NE(std::string(e.what()).find("more than 100000 entries"), std::string::npos) << e.what();
  EXPECT_EQ(decode_sweep_submission(target_sweep(1000), 1000).axes.targets.has_value(), true);
  EXPECT_EQ(refusal([] { decode_sweep_submission(target_sweep(1001), 1000); }).field(), "axes.targets");

  EXPECT_EQ(refusal([] { decode_sweep_submission(R"({"axes": {"mass_ratios": [1, 2, 3]}})", 2); }).field(),
            "axes.mass_ratios");
  EXPECT_EQ(refusal([] {
              decode_sweep_submission(R"({"axes": {"targets": {"x_m": [1], "y_m": [1, 2, 3]}}})", 2);
            }).field(),
            "axes.targets.y_m");
  EXPECT_EQ(refusal([] {
              decode_sweep_submission(
                  R"({"axes": {"fields": [{"path": "controller.zeta", "values": [1]},
                                          {"path": "controller.omega_n", "values": [1, 2, 3]}]}})",
                  2);
            }).field(),
            "axes.fields[1].values");
  EXPECT_EQ(refusal([] {
              decode_sweep_submission(R"({"axes": {"schedules": [{"type": "none"}, {"type": "none"},
                                                                  {"type": "none"}]}})",
                                      2);
            }).field(),
            "axes.schedules");
  // In a study, under its sweep's name.
  EXPECT_EQ(refusal([] {
              decode_study_submission(R"({"training": {"axes": {"mass_ratios": [1, 2, 3]}}})", 2);
            }).field(),
            "training.axes.mass_ratios");
  EXPECT_EQ(refusal([] {
              decode_study_submission(
                  R"({"training": {}, "validation": {"axes": {"mass_ratios": [1, 2, 3]}}})", 2);
            }).field(),
            "validation.axes.mass_ratios");
}

TEST(RequestLimits, ATargetHasTwoOrThreeCoordinatesWhileParsing) {
  const SpecError e = refusal([] {
    decode_sweep_submission(R"({"axes": {"targets": [[1, 1], [1, 2, 0, 4, 5, 6]]}})", kServerPoints);
  });
  EXPECT_EQ(e.field(), "axes.targets[1]");
  EXPECT_EQ(e.kind(), SpecError::Kind::Invalid);
  EXPECT_EQ(e.message(), "must be [x, y] or [x, y, z] (m)");
}

TEST(RequestLimits, ADocumentHoldsAtMostItsValues) {
  ParseLimits limits;
  limits.max_values = 11;
  EXPECT_NO_THROW(parse_json(R"({"a": [1, 2, 3]})", limits));  // object, array (4 each), three numbers
  const SpecError e = refusal([&] { parse_json(R"({"a": [1, 2, 3], "b": null})", limits); });
  EXPECT_EQ(e.field(), "");
  EXPECT_EQ(e.kind(), SpecError::Kind::OverLimit);
  EXPECT_EQ(e.message(), "holds more than 11 values (an array or object counting as 4)");
  // A job body has room for 2^16 values; an unknown member does not get past it.
  std::string junk = R"({"junk": [0)";
  for (int i = 0; i < (1 << 16); ++i) junk += ",0";
  junk += "]}";
  EXPECT_EQ(refusal([&] { parse_json(junk, request_limits(0)); }).kind(), SpecError::Kind::OverLimit);
  EXPECT_EQ(request_limits(kServerPoints).max_values, (std::size_t{1} << 16) + 12 * kServerPoints);
  // The largest lists a sweep may send fit: 1e5 targets [x, y, z] beside 1e5 mass ratios.
  std::string lists = R"({"axes": {"mass_ratios": [1)";
  for (std::uint64_t i = 1; i < kServerPoints; ++i) lists += ",1";
  lists += R"(], "targets": [[1, 1, 0])";
  for (std::uint64_t i = 1; i < kServerPoints; ++i) lists += ",[1, 1, 0]";
  lists += "]}, \"combination\": \"zip\"}";
  EXPECT_NO_THROW(parse_json(lists, request_limits(kServerPoints)));
}

TEST(RequestLimits, ArrayPathsMatchAnyIndex) {
  ParseLimits limits;
  limits.arrays.push_back({"a[].b", 1, "too long", SpecError::Kind::Invalid});
  EXPECT_NO_THROW(parse_json(R"({"a": [{"b": [1]}, {"b": []}], "b": [1, 2]})", limits));
  const SpecError e = refusal([&] { parse_json(R"({"a": [{"b": [1]}, {"b": [1, 2]}]})", limits); });
  EXPECT_EQ(e.field(), "a[1].b");
  EXPECT_EQ(e.message(), "too long");
  // An object at the path is not an array: the decoders say what it should be.
  EXPECT_NO_THROW(parse_json(R"({"a": [{"b": {"x": 1, "y": 2}}]})", limits));
}

// The peak resident memory of `work` in a fresh child process, in kB above
// what the child had before it (VmHWM: the high-water mark).
long peak_kb_of(const std::function<void()>& work) {
  const auto hwm_kb = [] {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line)) {
      if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
    }
    return -1L;
  };
  int fds[2];
  if (pipe(fds) != 0) return -1;
  const pid_t child = fork();
  if (child == 0) {
    close(fds[0]);
    const long before = hwm_kb();
    try {
      work();
    } catch (const std::exception&) {
    }
    const long peak = hwm_kb() - before;
    const ssize_t written = write(fds[1], &peak, sizeof peak);
    _exit(written == sizeof peak ? 0 : 1);
  }
  close(fds[1]);
  long peak = -1;
  if (read(fds[0], &peak, sizeof peak) != sizeof peak) peak = -1;
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  return peak;
}

TEST(RequestLimits, ARefusedMillionTargetBodyPeaksAtAFractionOfItsDom) {
  const std::string body = target_sweep(1000000);
  ASSERT_GE(body.size(), 6000000u);
  // The whole document, as the decoder built it before it counted (parse, then decode).
  const long whole_kb =
      peak_kb_of([&] { sweep_document_from_json(parse_json(body)); });
  const long refused_kb = peak_kb_of([&] { decode_sweep_submission(body, kServerPoints); });
  std::printf("peak above the body: whole document %ld kB, refused while parsing %ld kB\n", whole_kb,
              refused_kb);
  ASSERT_GT(whole_kb, 0);
  ASSERT_GE(refused_kb, 0);
  // 1e5 of the 1e6 targets are built before the refusal. Under
  // AddressSanitizer every block carries redzones and freed ones wait in
  // quarantine, so the same allocations take more.
#if defined(__SANITIZE_ADDRESS__)
  constexpr long kRefusedPeakBoundKb = 64 * 1024;
#else
  constexpr long kRefusedPeakBoundKb = 32 * 1024;
#endif
  EXPECT_LT(refused_kb, kRefusedPeakBoundKb);
  EXPECT_LT(refused_kb * 5, whole_kb);
}

}  // namespace
}  // namespace floatarm::server::codec
