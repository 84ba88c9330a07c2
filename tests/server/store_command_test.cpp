// `floatarm store copy` run as a subprocess on SQLite files: the summary
// line, the note on units that were running, and the exit codes of a
// refused target (2, nothing written) and of usage errors (2).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "floatarm/server/store/store.hpp"
#include "temp_folder.hpp"

namespace floatarm::server::store {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string quoted(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

class StoreCommand : public ::testing::Test {
 protected:
  CliRun run(std::initializer_list<std::string> args) {
    std::string command = quoted(FLOATARM_CLI_PATH);
    for (const std::string& arg : args) command.append(" ").append(quoted(arg));
    command += " > " + quoted(folder_.file("stdout")) + " 2> " + quoted(folder_.file("stderr"));
    const int status = std::system(command.c_str());
    CliRun result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = slurp(folder_.file("stdout"));
    result.err = slurp(folder_.file("stderr"));
    return result;
  }
  std::string file(const std::string& name) const { return folder_.file(name); }

 private:
  floatarm::testing::TempFolder folder_{"floatarm-store-command-test"};
};

TEST_F(StoreCommand, CopiesAFileAndSaysWhatWasRunning) {
  {
    auto source = open_store(file("source.db"));
    source->insert_job("{\"a\":1}");
    source->insert_job("{\"a\":2}");
    ASSERT_TRUE(source->claim_job("host/1/1#0"));
    source->insert_sweep("{\"s\":1}", {NewPoint{0, 1.0, 0.1, 0.2, 0.0, -1}, NewPoint{1, 2.0, 0.1, 0.2, 0.0, -1}});
  }
  const CliRun copied = run({"store", "copy", "--from", file("source.db"), "--to", file("target.db")});
  ASSERT_EQ(copied.exit_code, 0) << copied.err;
  EXPECT_NE(copied.out.find("floatarm: copied 5 rows (2 jobs, 0 job_trajectories, 1 sweeps, 2 sweep_points"),
            std::string::npos)
      << copied.out;
  EXPECT_NE(copied.out.find("1 jobs, 0 sweep points and 0 studies were running"), std::string::npos) << copied.out;
  EXPECT_NE(copied.err.find("copy: 5/5"), std::string::npos) << copied.err;  // progress, not a terminal
  auto target = open_store(file("target.db"));
  EXPECT_EQ(target->jobs(std::nullopt, {}).total, 2u);
  EXPECT_EQ(target->job(1)->state, State::Running);
  EXPECT_EQ(target->job(1)->lease_expires_ms, 0);
  EXPECT_EQ(target->sweep(1)->counts.queued, 2u);

  // Again into the same target: refused, exit 2, nothing written.
  const CliRun again = run({"store", "copy", "--from", file("source.db"), "--to", file("target.db")});
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("is not empty (2 jobs, 1 sweeps)"), std::string::npos) << again.err;
  EXPECT_EQ(again.out, "");
  EXPECT_EQ(target->jobs(std::nullopt, {}).total, 2u);
}

TEST_F(StoreCommand, UsageErrorsExitTwo) {
  EXPECT_EQ(run({"store", "copy", "--from", file("a.db")}).exit_code, 2);  // no --to
  EXPECT_EQ(run({"store", "move", "--from", file("a.db"), "--to", file("b.db")}).exit_code, 2);
  EXPECT_EQ(run({"store"}).exit_code, 2);
  const CliRun missing = run({"store", "copy", "--from", file("missing.db"), "--to", file("b.db")});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("does not exist"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(file("missing.db")));
  EXPECT_FALSE(fs::exists(file("b.db")));
  const CliRun scheme = run({"store", "copy", "--from", file("a.db"), "--to", "mysql://u:pw@h/db"});
  EXPECT_EQ(scheme.exit_code, 2);
  EXPECT_EQ(scheme.err.find("pw@"), std::string::npos) << scheme.err;
  const CliRun same = run({"store", "copy", "--from", file("a.db"), "--to", file("a.db")});
  EXPECT_EQ(same.exit_code, 2);
  EXPECT_NE(same.err.find("same store"), std::string::npos) << same.err;
  const CliRun help = run({"store", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("store copy --from FILE|URI --to FILE|URI"), std::string::npos);
}

}  // namespace
}  // namespace floatarm::server::store
