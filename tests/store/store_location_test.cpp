// What a `--db` value names (parse_store_location, open_store): file paths are
// SQLite files whatever characters they hold, PostgreSQL URIs and libpq's
// keyword form are PostgreSQL, any other scheme is refused before anything is
// created, and a password never reaches `redacted`, a message or location().
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "floatarm/server/store/store.hpp"
#include "store_test_support.hpp"
#ifdef FLOATARM_WITH_POSTGRESQL
#include "postgres_server.hpp"
#endif

namespace floatarm::server::store {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// The message parse_store_location throws for `location`, or "" if it does not throw.
std::string refusal(const std::string& location) {
  try {
    parse_store_location(location);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// The refusal names the forms that are accepted: a file, a URI, the keyword form.
void expect_names_accepted_forms(const std::string& message) {
  EXPECT_THAT(message, HasSubstr("file")) << message;
  EXPECT_THAT(message, HasSubstr("postgresql://")) << message;
  EXPECT_THAT(message, HasSubstr("keyword")) << message;
}

TEST(StoreLocation, FilePathsAreSqliteFilesKeptAsGiven) {
  // A ':' inside a path (a folder or file named "a:b") is not a scheme, nor
  // is a one-letter prefix; a path never looks like a libpq keyword.
  for (const std::string path : {"store.db", "data/store.db", "/var/lib/floatarm/store.db",
                                 "./a:b.db", "runs/a:b/store.db", "/tmp/x:y", "host.db",
                                 "c:store.db"}) {
    SCOPED_TRACE(path);
    const StoreLocation parsed = parse_store_location(path);
    EXPECT_EQ(parsed.kind, StoreLocation::Kind::SqliteFile);
    EXPECT_EQ(parsed.text, path);
    EXPECT_EQ(parsed.redacted, path);
  }
}

struct Secretive {
  std::string location;
  std::string kept;  // a part of the location that redaction must keep
};

const std::vector<Secretive>& postgres_locations_with_a_password() {
  static const std::vector<Secretive> locations = {
      {"postgresql://u:secret@h:5432/d", "h:5432/d"},
      {"postgres://u:secret@h/d", "h/d"},
      {"postgresql://u@h/d?password=secret&sslmode=disable", "sslmode=disable"},
      {"host=h dbname=d password=secret", "dbname=d"},
      {"host=h password = 'a secret' dbname=d", "dbname=d"},
  };
  return locations;
}

TEST(StoreLocation, PostgresqlFormsAreRecognisedAndTheirPasswordRedacted) {
  for (const auto& [location, kept] : postgres_locations_with_a_password()) {
    SCOPED_TRACE(location);
    if (!postgresql_supported()) {
      // Refused (this build cannot store there), and the message keeps the secret.
      const std::string message = refusal(location);
      EXPECT_THAT(message, HasSubstr("PostgreSQL"));
      EXPECT_THAT(message, Not(HasSubstr("secret")));
      continue;
    }
    const StoreLocation parsed = parse_store_location(location);
    EXPECT_EQ(parsed.kind, StoreLocation::Kind::Postgresql);
    EXPECT_EQ(parsed.text, location);  // libpq gets it whole
    EXPECT_THAT(parsed.redacted, Not(HasSubstr("secret")));
    EXPECT_THAT(parsed.redacted, HasSubstr("***"));
    EXPECT_THAT(parsed.redacted, HasSubstr(kept));
  }
}

TEST(StoreLocation, APostgresqlLocationWithoutAPasswordIsUnchangedWhenRedacted) {
  if (!postgresql_supported()) GTEST_SKIP() << "this build has no PostgreSQL backend";
  for (const std::string location : {"postgresql://u@h:5432/d", "host=h dbname=d user=u"}) {
    SCOPED_TRACE(location);
    const StoreLocation parsed = parse_store_location(location);
    EXPECT_EQ(parsed.kind, StoreLocation::Kind::Postgresql);
    EXPECT_EQ(parsed.redacted, location);
  }
}

TEST(StoreLocation, OtherSchemesAndTheEmptyValueAreRefusedNamingTheValue) {
  for (const std::string location :
       {"mysql://x", "postgresql:", "postgresql:x", "postgres:/d", "sqlite:x", "file:x",
        "sqlite:///tmp/x.db", "https://db.example/x"}) {
    SCOPED_TRACE(location);
    const std::string message = refusal(location);
    ASSERT_FALSE(message.empty()) << location << " was accepted";
    EXPECT_THAT(message, HasSubstr(location));
    expect_names_accepted_forms(message);
  }
  const std::string empty = refusal("");
  ASSERT_FALSE(empty.empty()) << "an empty --db was accepted";
  EXPECT_THAT(empty, HasSubstr("empty"));
  expect_names_accepted_forms(empty);
}

TEST(StoreLocation, ARefusedLocationsPasswordStaysOutOfTheMessage) {
  for (const std::string location :
       {"mysql://u:secret@h/d", "postgresql:u:secret@h/d", "redis://u:secret@h"}) {
    SCOPED_TRACE(location);
    const std::string message = refusal(location);
    ASSERT_FALSE(message.empty()) << location << " was accepted";
    EXPECT_THAT(message, Not(HasSubstr("secret")));
  }
}

TEST(StoreLocation, OpenStoreOfARefusedLocationCreatesNothing) {
  // Run where a file "sqlite:x" would appear if it were taken as a path.
  testing::TempFolder folder;
  const auto before = std::filesystem::current_path();
  std::filesystem::current_path(folder.path());
  for (const std::string location : {"sqlite:x", "file:x", "mysql://x"}) {
    SCOPED_TRACE(location);
    EXPECT_THROW(open_store(location), std::invalid_argument);
  }
  const bool empty = std::filesystem::is_empty(folder.path());
  std::filesystem::current_path(before);
  EXPECT_TRUE(empty) << "a refused location created a file";
}

TEST(StoreLocation, OpenStoreOfAFilePathIsSqliteAtThatPath) {
  testing::TempFolder folder;
  std::filesystem::create_directories(folder.path() / "a:b");
  const std::string path = folder.file("a:b/store.db");
  const auto store = open_store(path);
  EXPECT_EQ(store->backend(), "sqlite");
  EXPECT_EQ(store->location(), path);
  EXPECT_EQ(store->lease_ms(), StoreOptions{}.lease_ms);
  EXPECT_TRUE(std::filesystem::exists(path));
}

TEST(StoreLocation, OpenStoreKeepsTheLeaseItWasGiven) {
  testing::TempFolder folder;
  StoreOptions options;
  options.lease_ms = 1234;
  EXPECT_EQ(open_store(folder.file("s.db"), options)->lease_ms(), 1234);
}

TEST(StoreLocation, AnUnreachableDatabaseIsAnErrorNamingItWithoutItsPassword) {
  if (!postgresql_supported()) GTEST_SKIP() << "this build has no PostgreSQL backend";
  // A Unix socket in a folder that does not exist: refused at once, no network.
  const std::string location =
      "postgresql://u:secret@/d?host=%2Fnonexistent-floatarm-folder&port=1";
  try {
    open_store(location);
    ADD_FAILURE() << "opened an unreachable database";
  } catch (const std::invalid_argument& e) {
    ADD_FAILURE() << "a well-formed location was refused as malformed: " << e.what();
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_THAT(message, Not(HasSubstr("secret")));
    EXPECT_THAT(message, HasSubstr(parse_store_location(location).redacted));
  }
}

#ifdef FLOATARM_WITH_POSTGRESQL
TEST(StoreLocation, OpenStoreOfAPostgresqlUriConnectsAndNeverShowsThePassword) {
  floatarm::testing::PostgresServer* server = nullptr;
  FLOATARM_POSTGRES_OR_SKIP(server);
  floatarm::testing::TestDatabase db(*server, floatarm::testing::current_test_hint());
  // The test server trusts every local connection, so any password will do.
  std::string uri = db.uri();
  uri.replace(uri.find("://") + 3, server->user().size(), server->user() + ":secret");
  ASSERT_THAT(uri, HasSubstr(":secret@"));
  const auto store = open_store(uri);
  EXPECT_EQ(store->backend(), "postgresql");
  EXPECT_THAT(store->location(), Not(HasSubstr("secret")));
  // And it is a working store.
  const auto id = store->insert_job("{}");
  EXPECT_EQ(store->job(id)->state, State::Queued);
}

TEST(StoreLocation, OpenStoreOfTheKeywordFormConnects) {
  floatarm::testing::PostgresServer* server = nullptr;
  FLOATARM_POSTGRES_OR_SKIP(server);
  floatarm::testing::TestDatabase db(*server, floatarm::testing::current_test_hint());
  const auto store = open_store(db.conninfo() + " password=secret");
  EXPECT_EQ(store->backend(), "postgresql");
  EXPECT_THAT(store->location(), Not(HasSubstr("secret")));
  EXPECT_EQ(store->queued_units(), 0u);
}
#endif

}  // namespace
}  // namespace floatarm::server::store
