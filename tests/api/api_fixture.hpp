#pragma once
// The fixture every API test shares: a temporary folder, a `floatarm serve`
// on it (server_process.hpp), the CLI run as a subprocess for reference
// results, and the checks of docs/api.md's conventions (error bodies,
// timestamps, lists).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "server_process.hpp"

namespace floatarm::apitest {

inline const fs::path kCli = FLOATARM_CLI_PATH;
inline const fs::path kExamples = FLOATARM_EXAMPLES_DIR;

struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string shell_quoted(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Whether this program (and so, in this build, the server) runs under
// AddressSanitizer: the slow tests then use fewer or shorter points.
constexpr bool kSanitized =
#if defined(__SANITIZE_ADDRESS__)
    true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
    true;
#else
    false;
#endif
#else
    false;
#endif

// A scenario that runs for a while (about half a second of CPU in a release
// build: 3500 s of simulated movement without servos, inside the server's
// default budget of 3600 s), so a test can see it queued or running.
constexpr const char* kSlowScenario = R"({"movement_time_s": 3500, "servoing": {"max_servos": 0}})";

// A scenario of a millisecond or so.
constexpr const char* kQuickScenario = R"({"movement_time_s": 5, "servoing": {"max_servos": 0}})";

class ApiTest : public ::testing::Test {
 protected:
  void TearDown() override {
    if (server_ && server_->alive()) {
      const int status = server_->stop();
      EXPECT_TRUE(ServerProcess::exited_with(status, 0))
          << "the server did not stop cleanly: " << ServerProcess::describe_status(status)
          << "; stderr: " << server_->stderr_text();
    }
    server_.reset();
  }

  // Starts `floatarm serve` on dir_/floatarm.db (a second call after a
  // stop or kill restarts it on the same database).
  ServerProcess& start_server(ServerOptions options = {}) {
    if (!server_) server_ = std::make_unique<ServerProcess>(kCli, dir_ / "floatarm.db", options);
    server_->start();
    return *server_;
  }
  ServerProcess& server() { return *server_; }
  Api api() { return server_->api(); }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  CliRun run_cli(std::initializer_list<std::string> args) {
    std::string command = shell_quoted(kCli.string());
    for (const std::string& arg : args) command.append(" ").append(shell_quoted(arg));
    command += " > " + shell_quoted((dir_ / "cli-stdout").string()) + " 2> " +
               shell_quoted((dir_ / "cli-stderr").string());
    const int status = std::system(command.c_str());
    CliRun result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = read_file(dir_ / "cli-stdout");
    result.err = read_file(dir_ / "cli-stderr");
    return result;
  }

  TempDir dir_;
  std::unique_ptr<ServerProcess> server_;
};

// The error body of docs/api.md: {"error": "<message>", "field": "<path>" | null}.
inline ::testing::AssertionResult is_error(const Reply& r, int status,
                                           const std::optional<std::string>& field) {
  if (r.status != status) {
    return ::testing::AssertionFailure() << "expected status " << status << ", got "
                                         << r.describe();
  }
  if (!r.is_json()) return ::testing::AssertionFailure() << "error body is not JSON: " << r.body;
  const Json body = r.json();
  if (!body.is_object() || !body.contains("error") || !body["error"].is_string() ||
      body["error"].get<std::string>().empty()) {
    return ::testing::AssertionFailure() << "no \"error\" message: " << r.body;
  }
  if (!body.contains("field")) return ::testing::AssertionFailure() << "no \"field\": " << r.body;
  if (field) {
    if (!body["field"].is_string() || body["field"].get<std::string>() != *field) {
      return ::testing::AssertionFailure() << "expected field \"" << *field << "\": " << r.body;
    }
  }
  return ::testing::AssertionSuccess();
}

// "2026-12-15T02:10:00.123Z". Checked character by character: std::regex
// trips GCC 12's maybe-uninitialized warning in the sanitizer build.
inline bool matches_timestamp(const std::string& text) {
  static constexpr std::string_view kShape = "dddd-dd-ddTdd:dd:dd.dddZ";
  if (text.size() != kShape.size()) return false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const bool digit = text[i] >= '0' && text[i] <= '9';
    if (kShape[i] == 'd' ? !digit : text[i] != kShape[i]) return false;
  }
  return true;
}

inline ::testing::AssertionResult is_timestamp(const Json& value) {
  if (!value.is_string()) return ::testing::AssertionFailure() << "not a string: " << value;
  if (!matches_timestamp(value.get<std::string>())) {
    return ::testing::AssertionFailure() << "not ISO 8601 UTC with milliseconds: " << value;
  }
  return ::testing::AssertionSuccess();
}

// created_at <= started_at <= finished_at (the format sorts as text).
inline void expect_ordered_timestamps(Json item) {  // a copy: [] on a missing key gives null
  ASSERT_TRUE(is_timestamp(item["created_at"])) << item.dump();
  ASSERT_TRUE(is_timestamp(item["started_at"])) << item.dump();
  ASSERT_TRUE(is_timestamp(item["finished_at"])) << item.dump();
  EXPECT_LE(item["created_at"].get<std::string>(), item["started_at"].get<std::string>());
  EXPECT_LE(item["started_at"].get<std::string>(), item["finished_at"].get<std::string>());
}

inline void expect_healthy(Api& api) {
  const Reply r = api.get("/api/v1/health");
  ASSERT_EQ(r.status, 200) << r.describe();
  Json body = r.json();
  EXPECT_EQ(body["status"], "ok") << r.body;
}

// POST a document and return the 202 body (failing the test otherwise).
inline Json submit(Api& api, const std::string& path, const std::string& body) {
  const Reply r = api.post(path, body);
  EXPECT_EQ(r.status, 202) << "POST " << path << ": " << r.describe();
  if (r.status != 202 || !r.is_json()) return Json::object();
  Json j = r.json();
  EXPECT_TRUE(j.contains("id") && j["id"].is_number_integer()) << r.body;
  return j;
}

inline std::string url_of(const std::string& collection, const Json& id) {
  return "/api/v1/" + collection + "/" + std::to_string(id.get<long long>());
}

// The CSV lines of a body (the trailing newline gives no empty last line).
inline std::vector<std::string> csv_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

inline std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

}  // namespace floatarm::apitest
