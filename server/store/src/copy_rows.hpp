#pragma once
// What store_copy.cpp asks of each backend to copy rows between stores: a
// source that streams a table's rows in key order inside one read snapshot,
// and a sink that inserts them inside one write transaction. The tables and
// their columns are listed once here (kCopiedTables), the same names in both
// backends' schemas; values travel as plain typed cells.
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "floatarm/server/store/store.hpp"

namespace floatarm::server::store::copy {

// A column's logical type. Integer: SQLite INTEGER, PostgreSQL BIGINT or
// INTEGER; Real: REAL / DOUBLE PRECISION, NULL for a non-finite number;
// Text: TEXT; Boolean: SQLite 0/1, PostgreSQL BOOLEAN.
enum class Type { Integer, Real, Text, Boolean };

struct Column {
  std::string_view name;
  Type type;
};

struct Table {
  std::string_view name;
  std::span<const Column> columns;
  std::string_view order_by;  // the primary key: reads go in its order
  bool has_identity;          // `id` is a PostgreSQL identity to move past the copied ids
  int state_column;           // -1, or the column of a unit's state...
  int lease_column;           // ...and of its lease, set to 0 (passed) on copy
  std::uint64_t max_batch;    // fewer rows at a time for tables of large documents
};

// Every table of the schema (version 5) but queue_totals, which the target's
// triggers keep as the unit rows arrive; parents before children. A table or
// column added by a later migration must be added here (the copy refuses a
// schema whose column count differs).
std::span<const Table> copied_tables();

struct Cell {
  bool null = false;
  std::int64_t integer = 0;  // Integer, Boolean (0/1)
  double real = 0.0;         // Real
  std::string text;          // Text
};
using Row = std::vector<Cell>;

class RowSource {
 public:
  virtual ~RowSource() = default;
  // Where it is, without a password.
  virtual const std::string& location() const = 0;
  // Columns of `table` in the store's schema.
  virtual std::uint64_t column_count(const Table& table) = 0;
  virtual std::uint64_t count(const Table& table) = 0;
  // Every row of `table` in key order, handed to `take` at most `batch` at a
  // time (the vector may be reused by the next call).
  virtual void read(const Table& table, std::uint64_t batch,
                    const std::function<void(std::vector<Row>&)>& take) = 0;
};

class RowSink {
 public:
  virtual ~RowSink() = default;  // rolls back unless committed
  virtual const std::string& location() const = 0;
  virtual std::uint64_t column_count(const Table& table) = 0;
  virtual std::uint64_t count(const Table& table) = 0;
  // One integer from `sql` (the same text on both backends), in the write transaction.
  virtual std::int64_t query_int(const std::string& sql) = 0;
  virtual void insert(const Table& table, const std::vector<Row>& rows) = 0;
  // Moves identities past the largest ids, then commits.
  virtual void commit() = 0;
};

// A SQLite file's rows, read in one read transaction (a WAL snapshot).
std::unique_ptr<RowSource> sqlite_source(const std::string& path);
// A write transaction (BEGIN IMMEDIATE: other writers of the file wait).
std::unique_ptr<RowSink> sqlite_sink(const std::string& path);
#ifdef FLOATARM_WITH_POSTGRESQL
// A REPEATABLE READ, READ ONLY transaction, each table read through a cursor.
std::unique_ptr<RowSource> postgres_source(const StoreLocation& location);
// A transaction that first locks the unit tables against other writers
// (EXCLUSIVE: readers go on), so the emptiness it checks holds to the commit.
std::unique_ptr<RowSink> postgres_sink(const StoreLocation& location);
#endif

}  // namespace floatarm::server::store::copy
