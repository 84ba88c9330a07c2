#pragma once
// The PostgreSQL schema's numbered migrations (migrations.cpp), applied on
// open under an advisory lock so concurrent openers migrate once.
#include "pg_connection.hpp"

namespace floatarm::server::store::pg {

int latest_schema_version();
// Brings the database to the latest version and returns it; throws when the
// database is newer than this build.
int migrate(Connection& connection);

}  // namespace floatarm::server::store::pg
