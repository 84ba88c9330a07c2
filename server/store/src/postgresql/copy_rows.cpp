// The PostgreSQL side of a store copy (copy_rows.hpp): rows read through a
// cursor in one REPEATABLE READ snapshot; rows inserted a batch per statement
// (unnest of one array per column) in one transaction that holds the unit
// tables against other writers until it commits.
#include <memory>
#include <optional>
#include <string>

#include "../copy_rows.hpp"
#include "pg_connection.hpp"

namespace floatarm::server::store::copy {
namespace {

std::string column_list(const Table& table) {
  std::string list;
  for (const Column& column : table.columns) {
    if (!list.empty()) list += ", ";
    list += column.name;
  }
  return list;
}

// Columns of `table` as the connection's search_path finds it.
std::uint64_t schema_columns(pg::Connection& connection, const Table& table) {
  return connection
      .exec("SELECT COUNT(*) FROM pg_attribute WHERE attrelid = to_regclass($1::text) "
            "AND attnum > 0 AND NOT attisdropped",
            pg::Params().add(table.name))
      .uint64(0, 0);
}

std::uint64_t row_count(pg::Connection& connection, const Table& table) {
  return connection.exec("SELECT COUNT(*) FROM " + std::string(table.name)).uint64(0, 0);
}

const char* array_type(Type type) {
  switch (type) {
    case Type::Integer:
      return "bigint[]";  // assigned to INTEGER columns too
    case Type::Real:
      return "double precision[]";
    case Type::Text:
      return "text[]";
    case Type::Boolean:
      return "boolean[]";
  }
  return "text[]";
}

class PostgresSource final : public RowSource {
 public:
  explicit PostgresSource(const StoreLocation& location)
      : connection_(location.text, location.redacted),
        snapshot_(connection_, pg::Transaction::Mode::Snapshot) {}

  const std::string& location() const override { return connection_.redacted(); }
  std::uint64_t column_count(const Table& table) override { return schema_columns(connection_, table); }
  std::uint64_t count(const Table& table) override { return row_count(connection_, table); }

  void read(const Table& table, std::uint64_t batch,
            const std::function<void(std::vector<Row>&)>& take) override {
    connection_.exec_script("DECLARE floatarm_copy NO SCROLL CURSOR FOR SELECT " + column_list(table) +
                            " FROM " + std::string(table.name) + " ORDER BY " +
                            std::string(table.order_by));
    const std::string fetch = "FETCH " + std::to_string(batch) + " FROM floatarm_copy";
    std::vector<Row> rows;
    for (;;) {
      const pg::Result result = connection_.query(fetch);
      if (result.rows() == 0) break;
      rows.clear();
      rows.reserve(static_cast<std::size_t>(result.rows()));
      for (int r = 0; r < result.rows(); ++r) {
        Row row(table.columns.size());
        for (std::size_t i = 0; i < table.columns.size(); ++i) {
          const int c = static_cast<int>(i);
          Cell& cell = row[i];
          cell.null = result.is_null(r, c);
          if (cell.null) continue;
          switch (table.columns[i].type) {
            case Type::Integer:
              cell.integer = result.int64(r, c);
              break;
            case Type::Boolean:
              cell.integer = result.boolean(r, c) ? 1 : 0;
              break;
            case Type::Real:
              cell.real = *result.optional_double(r, c);
              break;
            case Type::Text:
              cell.text = result.text(r, c);
              break;
          }
        }
        rows.push_back(std::move(row));
      }
      take(rows);
    }
    connection_.exec_script("CLOSE floatarm_copy");
  }

 private:
  pg::Connection connection_;
  pg::Transaction snapshot_;
};

class PostgresSink final : public RowSink {
 public:
  explicit PostgresSink(const StoreLocation& location)
      : connection_(location.text, location.redacted), transaction_(connection_) {
    // Submissions, claims and other copies wait for this one; plain reads do not.
    connection_.exec_script("LOCK TABLE jobs, sweeps, studies, idempotency_keys IN EXCLUSIVE MODE");
  }

  const std::string& location() const override { return connection_.redacted(); }
  std::uint64_t column_count(const Table& table) override { return schema_columns(connection_, table); }
  std::uint64_t count(const Table& table) override { return row_count(connection_, table); }

  std::int64_t query_int(const std::string& sql) override { return connection_.exec(sql).int64(0, 0); }

  void insert(const Table& table, const std::vector<Row>& rows) override {
    if (rows.empty()) return;
    std::string arrays;
    for (std::size_t i = 0; i < table.columns.size(); ++i) {
      if (!arrays.empty()) arrays += ", ";
      // Piece by piece: GCC 12 warns (-Wrestrict, falsely) on "$" + std::to_string(...).
      arrays += '$';
      arrays += std::to_string(i + 1);
      arrays += "::";
      arrays += array_type(table.columns[i].type);
    }
    const std::string sql = "INSERT INTO " + std::string(table.name) + " (" + column_list(table) +
                            ") SELECT * FROM unnest(" + arrays + ")";
    pg::Params params;
    for (std::size_t i = 0; i < table.columns.size(); ++i) {
      pg::ArrayLiteral array;
      for (const Row& row : rows) {
        const Cell& cell = row[i];
        if (cell.null) {
          array.add_null();
          continue;
        }
        switch (table.columns[i].type) {
          case Type::Integer:
            array.add(cell.integer);
            break;
          case Type::Boolean:
            array.add(cell.integer != 0);
            break;
          case Type::Real:
            array.add(cell.real);
            break;
          case Type::Text:
            array.add(std::string_view(cell.text));
            break;
        }
      }
      params.add_array(array.finish());
    }
    connection_.exec(sql, params);
  }

  void commit() override {
    // The next generated id follows the largest copied one. (setval is not
    // undone by a rollback; a failed commit only leaves a gap in the ids.)
    for (const Table& table : copied_tables()) {
      if (!table.has_identity) continue;
      const std::string name(table.name);
      connection_.exec("SELECT setval(pg_get_serial_sequence('" + name + "', 'id'), COALESCE(MAX(id), 0) + 1, "
                       "false) FROM " + name);
    }
    transaction_.commit();
  }

 private:
  pg::Connection connection_;
  pg::Transaction transaction_;
};

}  // namespace

std::unique_ptr<RowSource> postgres_source(const StoreLocation& location) {
  return std::make_unique<PostgresSource>(location);
}

std::unique_ptr<RowSink> postgres_sink(const StoreLocation& location) {
  return std::make_unique<PostgresSink>(location);
}

}  // namespace floatarm::server::store::copy
