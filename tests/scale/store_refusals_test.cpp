// --db refusals of `floatarm serve` and `floatarm worker` in a build with
// PostgreSQL: a scheme floatarm does not store to is a usage error (exit 2),
// a PostgreSQL server that cannot be reached a failure (nonzero), and neither
// message ever shows the password. The unreachable server is a closed port on
// the loopback address: nothing leaves the machine.

#include "scale_fixture.hpp"

namespace floatarm::apitest {
namespace {

struct Refusal {
  const char* db;
  int exit_code;  // -1: any nonzero code
};

constexpr Refusal kRefusals[] = {
    {"mysql://x", 2},
    {"mysql://u:secret@127.0.0.1/db", 2},
    {"postgresql:u:secret@127.0.0.1/db", 2},  // "//" forgotten
    {"postgresql://u:secret@127.0.0.1:1/db", -1},
    {"postgres://u:secret@127.0.0.1:1/db?connect_timeout=5", -1},
    {"postgresql://u@127.0.0.1:1/db?password=secret", -1},
    {"host=127.0.0.1 port=1 user=u password=secret dbname=db", -1},
};

TEST_F(ScaleTest, RefusedAndUnreachableStoresExitWithoutShowingThePassword) {
  for (const char* command : {"serve", "worker"}) {
    for (const Refusal& refusal : kRefusals) {
      SCOPED_TRACE(std::string(command) + " --db " + refusal.db);
      const CliRun run = std::string(command) == "serve"
                             ? run_cli({"serve", "--db", refusal.db, "--port", "0", "--workers", "0"})
                             : run_cli({"worker", "--db", refusal.db, "--threads", "1"});
      if (refusal.exit_code >= 0) {
        EXPECT_EQ(run.exit_code, refusal.exit_code) << run.err;
      } else {
        EXPECT_NE(run.exit_code, 0) << run.err;
        EXPECT_NE(run.exit_code, 2) << "an unreachable server is not a usage error: " << run.err;
      }
      EXPECT_FALSE(run.err.empty()) << "no message";
      EXPECT_EQ(run.err.find("secret"), std::string::npos) << run.err;
      EXPECT_EQ(run.out.find("secret"), std::string::npos) << run.out;
      EXPECT_EQ(run.out.find("listening"), std::string::npos) << run.out;
    }
  }
}

}  // namespace
}  // namespace floatarm::apitest
