#pragma once
// libpq, wrapped in what the store needs: a connection that prepares each
// statement once (by its text) and runs it with text parameters, results
// owned by RAII, and errors that say whether the connection is gone (the pool
// then drops it) or the transaction lost a race (deadlock, serialization: the
// caller retries). Messages name the redacted location, never a password.
#include <libpq-fe.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace floatarm::server::store::pg {

// A failed statement or connection. `sqlstate` is PostgreSQL's error code
// ("" when the server sent none, e.g. the connection dropped).
class Error : public std::runtime_error {
 public:
  Error(const std::string& message, std::string sqlstate, bool connection_lost)
      : std::runtime_error(message), sqlstate_(std::move(sqlstate)), connection_lost_(connection_lost) {}
  const std::string& sqlstate() const { return sqlstate_; }
  bool connection_lost() const { return connection_lost_; }
  // A deadlock or serialization failure: the transaction may simply run again.
  bool retryable() const { return sqlstate_ == "40P01" || sqlstate_ == "40001"; }

 private:
  std::string sqlstate_;
  bool connection_lost_;
};

// One PGresult, cleared when it goes out of scope. Values are read in text
// form (the default), which round-trips doubles since PostgreSQL 12.
class Result {
 public:
  explicit Result(PGresult* result) : result_(result) {}
  ~Result() { PQclear(result_); }
  Result(Result&& other) noexcept : result_(other.result_) { other.result_ = nullptr; }
  Result& operator=(Result&&) = delete;
  Result(const Result&) = delete;

  int rows() const { return PQntuples(result_); }
  bool is_null(int row, int column) const { return PQgetisnull(result_, row, column) != 0; }
  std::string text(int row, int column) const;
  std::int64_t int64(int row, int column) const;  // NULL reads as 0
  std::uint64_t uint64(int row, int column) const;
  int int32(int row, int column) const { return static_cast<int>(int64(row, column)); }
  bool boolean(int row, int column) const;
  double double_or_nan(int row, int column) const;  // NULL (a non-finite number) reads as NaN
  std::optional<double> optional_double(int row, int column) const;
  // A one-dimensional bigint[] without NULLs ("{1,2,3}" in text form).
  std::vector<std::int64_t> int64_array(int row, int column) const;

 private:
  friend class Connection;
  PGresult* result_;
};

// Parameters in text form; a std::nullopt is SQL NULL.
class Params {
 public:
  Params& add(std::string_view value) { values_.emplace_back(std::string(value)); return *this; }
  Params& add(const std::string& value) { values_.emplace_back(value); return *this; }
  Params& add(const char* value) { values_.emplace_back(std::string(value)); return *this; }
  Params& add(std::int64_t value) { values_.emplace_back(std::to_string(value)); return *this; }
  Params& add(std::uint64_t value) { values_.emplace_back(std::to_string(value)); return *this; }
  Params& add(int value) { values_.emplace_back(std::to_string(value)); return *this; }
  Params& add(bool value) { values_.emplace_back(value ? "t" : "f"); return *this; }
  // Not finite -> NULL, as the SQLite backend stores them.
  Params& add(double value);
  Params& add(std::optional<double> value);
  Params& add_null() { values_.emplace_back(std::nullopt); return *this; }
  // An array literal ("{...}") built by ArrayLiteral.
  Params& add_array(std::string literal) { values_.emplace_back(std::move(literal)); return *this; }

  int size() const { return static_cast<int>(values_.size()); }
  std::vector<const char*> pointers() const;

 private:
  std::vector<std::optional<std::string>> values_;
};

// A one-dimensional array in PostgreSQL's text form, for unnest($n::type[]):
// many rows in one statement.
class ArrayLiteral {
 public:
  void add(std::int64_t value) { separate(); text_ += std::to_string(value); }
  void add(std::uint64_t value) { separate(); text_ += std::to_string(value); }
  void add(int value) { separate(); text_ += std::to_string(value); }
  void add(bool value) { separate(); text_ += value ? "t" : "f"; }
  void add(double value);  // not finite -> NULL
  void add(std::string_view value);  // quoted and escaped
  void add_null() { separate(); text_ += "NULL"; }
  std::string finish() { return text_ + "}"; }

 private:
  void separate() { text_ += first_ ? "" : ","; first_ = false; }
  std::string text_ = "{";
  bool first_ = true;
};

class Connection {
 public:
  // `conninfo` is the location as given (URI or keyword form; libpq reads
  // the password from it, PGPASSWORD or the passfile); `redacted` is what
  // messages say instead.
  Connection(const std::string& conninfo, std::string redacted);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Runs `sql` (prepared on this connection on first use) with `params`.
  Result exec(const std::string& sql, const Params& params = {});
  // Runs one or more statements without parameters (transaction control, the schema).
  void exec_script(const std::string& sql);
  // Runs one statement without preparing it and returns its rows: for FETCH
  // from a cursor, which PostgreSQL cannot prepare.
  Result query(const std::string& sql);

  // False once the connection broke: the pool drops it.
  bool healthy() const;

  // LISTEN/NOTIFY (listener.cpp): waits up to `timeout_ms` for a
  // notification on a channel this connection LISTENs to; true when one (or
  // more) arrived. Throws Error when the connection breaks.
  bool wait_for_notification(int timeout_ms);
  const std::string& redacted() const { return redacted_; }

 private:
  [[noreturn]] void fail(const PGresult* result, const std::string& what);

  PGconn* connection_ = nullptr;
  std::string redacted_;
  std::unordered_map<std::string, std::string> prepared_;  // sql -> statement name
  bool broken_ = false;
};

// BEGIN on construction, ROLLBACK unless commit() was called.
class Transaction {
 public:
  enum class Mode { ReadWrite, Snapshot };  // Snapshot: REPEATABLE READ, READ ONLY
  explicit Transaction(Connection& connection, Mode mode = Mode::ReadWrite);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Connection& connection_;
  bool open_ = true;
};

}  // namespace floatarm::server::store::pg
