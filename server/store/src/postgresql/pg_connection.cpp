// libpq wrapped (pg_connection.hpp).
#include "pg_connection.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace floatarm::server::store::pg {
namespace {

std::string format_double(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

// libpq's messages span lines ("server closed the connection
// unexpectedly\n\tThis probably means..."); ours are one line.
std::string trimmed(const char* message) {
  std::string text;
  for (const char* c = message ? message : ""; *c != '\0'; ++c) {
    const bool space = *c == '\n' || *c == '\t';
    if (space && (text.empty() || text.back() == ' ')) continue;
    text += space ? ' ' : *c;
  }
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

// Class 08 (connection exception) and 57P01..57P03 (the server is shutting
// down or restarting): this connection is no use any more.
bool is_connection_error(const std::string& sqlstate) {
  return sqlstate.rfind("08", 0) == 0 || sqlstate == "57P01" || sqlstate == "57P02" ||
         sqlstate == "57P03";
}

void ignore_notice(void*, const char*) {}

}  // namespace

std::string Result::text(int row, int column) const {
  return std::string(PQgetvalue(result_, row, column),
                     static_cast<std::size_t>(PQgetlength(result_, row, column)));
}

std::int64_t Result::int64(int row, int column) const {
  const char* value = PQgetvalue(result_, row, column);
  std::int64_t parsed = 0;
  std::from_chars(value, value + PQgetlength(result_, row, column), parsed);
  return parsed;
}

std::uint64_t Result::uint64(int row, int column) const {
  const std::int64_t value = int64(row, column);
  return value < 0 ? 0 : static_cast<std::uint64_t>(value);
}

bool Result::boolean(int row, int column) const {
  const char* value = PQgetvalue(result_, row, column);
  return value[0] == 't' || value[0] == '1';
}

double Result::double_or_nan(int row, int column) const {
  if (is_null(row, column)) return std::nan("");
  return std::strtod(PQgetvalue(result_, row, column), nullptr);
}

std::optional<double> Result::optional_double(int row, int column) const {
  if (is_null(row, column)) return std::nullopt;
  return std::strtod(PQgetvalue(result_, row, column), nullptr);
}

std::vector<std::int64_t> Result::int64_array(int row, int column) const {
  std::vector<std::int64_t> values;
  const char* text = PQgetvalue(result_, row, column);
  const char* const end = text + PQgetlength(result_, row, column);
  // Past the "{", then a number and its "," (or the closing "}") each time round.
  for (const char* at = text + 1; at < end; ++at) {
    std::int64_t value = 0;
    const auto parsed = std::from_chars(at, end, value);
    if (parsed.ec != std::errc()) break;  // "}" of an empty array
    values.push_back(value);
    at = parsed.ptr;
  }
  return values;
}

Params& Params::add(double value) {
  if (!std::isfinite(value)) return add_null();
  values_.emplace_back(format_double(value));
  return *this;
}

Params& Params::add(std::optional<double> value) {
  return value ? add(*value) : add_null();
}

std::vector<const char*> Params::pointers() const {
  std::vector<const char*> out;
  out.reserve(values_.size());
  for (const auto& value : values_) out.push_back(value ? value->c_str() : nullptr);
  return out;
}

void ArrayLiteral::add(double value) {
  separate();
  text_ += std::isfinite(value) ? format_double(value) : "NULL";
}

void ArrayLiteral::add(std::string_view value) {
  separate();
  text_ += '"';
  for (const char c : value) {
    if (c == '"' || c == '\\') text_ += '\\';
    text_ += c;
  }
  text_ += '"';
}

Connection::Connection(const std::string& conninfo, std::string redacted)
    : redacted_(std::move(redacted)) {
  // expand_dbname: the location may be a URI or the keyword form; the
  // application name tells a DBA's pg_stat_activity who we are.
  const char* keywords[] = {"dbname", "fallback_application_name", nullptr};
  const char* values[] = {conninfo.c_str(), "floatarm", nullptr};
  connection_ = PQconnectdbParams(keywords, values, 1);
  if (connection_ == nullptr) {
    throw Error("PostgreSQL: out of memory connecting to " + redacted_, "", true);
  }
  if (PQstatus(connection_) != CONNECTION_OK) {
    const std::string message = trimmed(PQerrorMessage(connection_));
    PQfinish(connection_);
    connection_ = nullptr;
    throw Error("PostgreSQL: cannot connect to " + redacted_ + ": " + message, "08006", true);
  }
  // "relation already exists, skipping" and the like are not for the log.
  PQsetNoticeProcessor(connection_, ignore_notice, nullptr);
}

Connection::~Connection() {
  if (connection_ != nullptr) PQfinish(connection_);
}

bool Connection::healthy() const {
  return !broken_ && connection_ != nullptr && PQstatus(connection_) == CONNECTION_OK;
}

void Connection::fail(const PGresult* result, const std::string& what) {
  const char* state = result ? PQresultErrorField(result, PG_DIAG_SQLSTATE) : nullptr;
  const std::string sqlstate = state ? state : "";
  const bool lost = PQstatus(connection_) != CONNECTION_OK || is_connection_error(sqlstate);
  if (lost) broken_ = true;
  const std::string message =
      trimmed(result ? PQresultErrorMessage(result) : PQerrorMessage(connection_));
  throw Error("PostgreSQL (" + redacted_ + "): " + what + ": " +
                  (message.empty() ? trimmed(PQerrorMessage(connection_)) : message),
              sqlstate, lost);
}

Result Connection::exec(const std::string& sql, const Params& params) {
  if (!healthy()) throw Error("PostgreSQL (" + redacted_ + "): the connection is closed", "", true);
  auto prepared = prepared_.find(sql);
  if (prepared == prepared_.end()) {
    const std::string name = "floatarm_" + std::to_string(prepared_.size());
    // Types come from the statement's casts and columns.
    Result made(PQprepare(connection_, name.c_str(), sql.c_str(), 0, nullptr));
    if (PQresultStatus(made.result_) != PGRES_COMMAND_OK) fail(made.result_, "prepare");
    prepared = prepared_.emplace(sql, name).first;
  }
  const std::vector<const char*> values = params.pointers();
  Result result(PQexecPrepared(connection_, prepared->second.c_str(), params.size(),
                               values.data(), nullptr, nullptr, 0));
  const ExecStatusType status = PQresultStatus(result.result_);
  if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK) fail(result.result_, "query");
  return result;
}

void Connection::exec_script(const std::string& sql) {
  if (!healthy()) throw Error("PostgreSQL (" + redacted_ + "): the connection is closed", "", true);
  Result result(PQexec(connection_, sql.c_str()));
  const ExecStatusType status = PQresultStatus(result.result_);
  if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK) fail(result.result_, "statement");
}

Result Connection::query(const std::string& sql) {
  if (!healthy()) throw Error("PostgreSQL (" + redacted_ + "): the connection is closed", "", true);
  Result result(PQexec(connection_, sql.c_str()));
  const ExecStatusType status = PQresultStatus(result.result_);
  if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK) fail(result.result_, "query");
  return result;
}

Transaction::Transaction(Connection& connection, Mode mode) : connection_(connection) {
  connection_.exec_script(mode == Mode::Snapshot ? "BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY"
                                                 : "BEGIN");
}

Transaction::~Transaction() {
  if (!open_ || !connection_.healthy()) return;
  try {
    connection_.exec_script("ROLLBACK");
  } catch (...) {
    // The connection broke meanwhile; the pool drops it, the server rolls back.
  }
}

void Transaction::commit() {
  open_ = false;
  connection_.exec_script("COMMIT");
}

}  // namespace floatarm::server::store::pg
