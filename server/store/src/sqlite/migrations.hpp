#pragma once
// The schema as numbered migrations: migration k brings a file from version
// k-1 to k, and the file's version is PRAGMA user_version.
#include <string>
#include <vector>

#include "sqlite_connection.hpp"

namespace floatarm::server::store {

// Migration k is element k-1; the last one's number is the latest version.
const std::vector<std::string>& migrations();
int latest_schema_version();

// Applies the missing migrations in one IMMEDIATE transaction (two servers
// starting on the same new file do not both create it) and returns the
// version. A file at the latest version is left untouched; a file from newer
// code is refused with a std::runtime_error naming both versions and the file.
int migrate(sqlite::Connection& connection);

}  // namespace floatarm::server::store
