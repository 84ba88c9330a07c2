// The RAII wrappers of sqlite_connection.hpp.
#include "sqlite_connection.hpp"

#include <sqlite3.h>

#include <cmath>
#include <stdexcept>

namespace floatarm::server::store::sqlite {
namespace {
constexpr int kBusyTimeoutMs = 5000;
}  // namespace

// ---------------------------------------------------------------- Statement
Statement::Statement(Connection& connection, std::string_view sql) : connection_(connection) {
  if (sqlite3_prepare_v3(connection_.handle(), sql.data(), static_cast<int>(sql.size()),
                         SQLITE_PREPARE_PERSISTENT, &stmt_, nullptr) != SQLITE_OK) {
    connection_.fail("cannot prepare \"" + std::string(sql) + "\"");
  }
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::bind(int index, std::int64_t value) {
  if (sqlite3_bind_int64(stmt_, index, value) != SQLITE_OK) connection_.fail("cannot bind");
  return *this;
}

Statement& Statement::bind(int index, std::uint64_t value) {
  return bind(index, static_cast<std::int64_t>(value));
}

Statement& Statement::bind(int index, double value) {
  if (!std::isfinite(value)) return bind_null(index);
  if (sqlite3_bind_double(stmt_, index, value) != SQLITE_OK) connection_.fail("cannot bind");
  return *this;
}

Statement& Statement::bind(int index, std::string_view value) {
  if (sqlite3_bind_text64(stmt_, index, value.data(), value.size(), SQLITE_TRANSIENT,
                          SQLITE_UTF8) != SQLITE_OK) {
    connection_.fail("cannot bind");
  }
  return *this;
}

Statement& Statement::bind(int index, std::optional<double> value) {
  return value ? bind(index, *value) : bind_null(index);
}

Statement& Statement::bind_null(int index) {
  if (sqlite3_bind_null(stmt_, index) != SQLITE_OK) connection_.fail("cannot bind");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  connection_.fail(std::string("cannot run \"") + sqlite3_sql(stmt_) + "\"");
}

void Statement::run() {
  while (step()) {
  }
}

void Statement::reset() {
  // The error of a failed step is reported by step(); reset only repeats it.
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

bool Statement::is_null(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

std::int64_t Statement::column_int64(int column) const {
  return sqlite3_column_int64(stmt_, column);
}

double Statement::column_double_or_nan(int column) const {
  return is_null(column) ? std::nan("") : sqlite3_column_double(stmt_, column);
}

std::optional<double> Statement::column_optional_double(int column) const {
  if (is_null(column)) return std::nullopt;
  return sqlite3_column_double(stmt_, column);
}

std::string Statement::column_text(int column) const {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  if (text == nullptr) return {};
  return std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)));
}

// ---------------------------------------------------------------- Connection
Connection::Connection(std::string path) : path_(std::move(path)) {
  const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
  if (sqlite3_open_v2(path_.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    // db_ may hold an error message even when opening failed; read it, then close.
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("cannot open the database: " + message + " (" + path_ + ")");
  }
  sqlite3_extended_result_codes(db_, 1);
  try {
    sqlite3_busy_timeout(db_, kBusyTimeoutMs);
    // journal_mode answers with a row; exec() ignores it. A file that cannot
    // be written fails here, the first statement that touches it.
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=NORMAL");
    // Checkpoints run on the store's own thread (checkpointer.hpp), not in a COMMIT.
    exec("PRAGMA wal_autocheckpoint=0");
    exec("PRAGMA foreign_keys=ON");
    // 32 MiB of page cache (an upper bound, filled on use) instead of 2 MiB:
    // a sweep of 100 000 points with its indices is about 35 MB, and a smaller
    // cache spills dirty pages to the WAL repeatedly while one is inserted.
    exec("PRAGMA cache_size=-32768");
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

Connection::~Connection() {
  // Statements first: sqlite3_close refuses while any is unfinalised.
  statements_.clear();
  sqlite3_close(db_);
}

void Connection::exec(std::string_view sql) {
  // sqlite3_exec needs a NUL-terminated string.
  const std::string text(sql);
  char* message = nullptr;
  if (sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string error = message ? message : sqlite3_errmsg(db_);
    sqlite3_free(message);
    throw std::runtime_error("cannot run \"" + text + "\": " + error + " (" + path_ + ")");
  }
}

StatementUse Connection::prepare(const std::string& sql) {
  auto found = statements_.find(sql);
  if (found == statements_.end()) {
    found = statements_.emplace(sql, std::make_unique<Statement>(*this, sql)).first;
  }
  return StatementUse(*found->second);
}

std::int64_t Connection::changes() const { return sqlite3_changes64(db_); }

void Connection::fail(std::string_view what) const {
  throw std::runtime_error(std::string(what) + ": " + sqlite3_errmsg(db_) + " (" + path_ + ")");
}

// ---------------------------------------------------------------- Transaction
Transaction::Transaction(Connection& connection, Mode mode) : connection_(connection) {
  if (mode == Mode::Immediate && connection_.writer_lock()) writer_ = std::unique_lock(*connection_.writer_lock());
  connection_.exec(mode == Mode::Immediate ? "BEGIN IMMEDIATE" : "BEGIN");
}

Transaction::~Transaction() {
  if (!open_) return;
  // A destructor must not throw; a failed rollback leaves SQLite to roll back
  // when the connection closes.
  sqlite3_exec(connection_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::commit() {
  connection_.exec("COMMIT");
  open_ = false;
}

}  // namespace floatarm::server::store::sqlite
