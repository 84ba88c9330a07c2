#pragma once
// RAII over the SQLite C API, in the style of SQLiteCpp: a Connection owns one
// sqlite3* (closed in its destructor) and caches its prepared statements by SQL
// text; a Statement binds by index, steps and reads columns; a Transaction
// rolls back unless committed. Every error is a std::runtime_error carrying
// sqlite3_errmsg and the file's path, so a log line says which database failed.
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>

struct sqlite3;
struct sqlite3_stmt;

namespace floatarm::server::store::sqlite {

class Connection;

class Statement {
 public:
  Statement(Connection& connection, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Indices start at 1, as in SQL. A non-finite double is bound as NULL
  // (SQLite would store NaN as NULL anyway; infinities become NULL here too).
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind(int index, std::uint64_t value);
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view value);  // copied (SQLITE_TRANSIENT)
  Statement& bind(int index, const std::string& value) {
    return bind(index, std::string_view(value));
  }
  Statement& bind(int index, const char* value) { return bind(index, std::string_view(value)); }
  Statement& bind(int index, std::optional<double> value);
  Statement& bind_null(int index);

  // True while a row is available; false once the statement is done.
  bool step();
  // Runs a statement that returns no rows (or ignores them).
  void run();
  // Ready to run again with new bindings.
  void reset();

  bool is_null(int column) const;
  std::int64_t column_int64(int column) const;
  int column_int(int column) const { return static_cast<int>(column_int64(column)); }
  std::uint64_t column_uint64(int column) const {
    return static_cast<std::uint64_t>(column_int64(column));
  }
  double column_double_or_nan(int column) const;  // NULL -> NaN
  std::optional<double> column_optional_double(int column) const;
  std::string column_text(int column) const;  // NULL -> ""

 private:
  Connection& connection_;
  sqlite3_stmt* stmt_ = nullptr;
};

// A cached statement in use: reset (and its bindings cleared) when the use
// ends, so the next user of the same SQL text starts clean.
class StatementUse {
 public:
  explicit StatementUse(Statement& statement) : statement_(&statement) {}
  ~StatementUse() { statement_->reset(); }
  StatementUse(const StatementUse&) = delete;
  StatementUse& operator=(const StatementUse&) = delete;
  Statement* operator->() { return statement_; }
  Statement& operator*() { return *statement_; }

 private:
  Statement* statement_;
};

class Connection {
 public:
  // Opens (creating) the file and applies the per-connection settings: WAL,
  // synchronous=NORMAL (durable at every checkpoint, never corrupt), a busy
  // timeout so writers queue instead of failing, and foreign keys.
  explicit Connection(std::string path);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  const std::string& path() const { return path_; }
  sqlite3* handle() { return db_; }

  // Statements without parameters or results (schema, pragmas, BEGIN/COMMIT).
  void exec(std::string_view sql);
  // The statement for this SQL text, prepared once per connection.
  StatementUse prepare(const std::string& sql);
  std::int64_t changes() const;

  // Throws std::runtime_error "<what>: <sqlite3_errmsg> (<path>)".
  [[noreturn]] void fail(std::string_view what) const;

  // The lock that writers of this file in this process take in turn (see
  // Transaction); null for a connection outside the pool.
  void set_writer_lock(std::mutex* lock) { writer_lock_ = lock; }
  std::mutex* writer_lock() const { return writer_lock_; }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
  std::mutex* writer_lock_ = nullptr;
  std::unordered_map<std::string, std::unique_ptr<Statement>> statements_;
};

// BEGIN IMMEDIATE takes the write lock at once, so two writers never both read
// and then collide on upgrading (which would fail with SQLITE_BUSY without
// waiting). Writers of this process first queue on the pool's writer lock: a
// mutex wakes the next writer as soon as the last one commits, where SQLite's
// busy handler would sleep and poll (1, 2, 5 ... 100 ms), which under load
// gave submissions 100 ms–1 s tails and, past the busy timeout, failures. The
// busy timeout still covers another process on the same file.
class Transaction {
 public:
  enum class Mode { Immediate, Deferred };
  explicit Transaction(Connection& connection, Mode mode = Mode::Immediate);
  ~Transaction();  // rolls back unless committed
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Connection& connection_;
  std::unique_lock<std::mutex> writer_;  // held from BEGIN IMMEDIATE to COMMIT/ROLLBACK
  bool open_ = true;
};

}  // namespace floatarm::server::store::sqlite
