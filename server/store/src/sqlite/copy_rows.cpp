// The SQLite side of a store copy (copy_rows.hpp): rows read in one read
// transaction, rows inserted in one write transaction, one prepared
// statement per table.
#include <memory>
#include <string>

#include "../copy_rows.hpp"
#include "sqlite_connection.hpp"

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

std::uint64_t schema_columns(sqlite::Connection& connection, const Table& table) {
  // The table-valued form of PRAGMA table_info takes the name as a value.
  auto query = connection.prepare("SELECT COUNT(*) FROM pragma_table_info(?1)");
  query->bind(1, table.name);
  query->step();
  return query->column_uint64(0);
}

std::uint64_t row_count(sqlite::Connection& connection, const Table& table) {
  auto query = connection.prepare("SELECT COUNT(*) FROM " + std::string(table.name));
  query->step();
  return query->column_uint64(0);
}

class SqliteSource final : public RowSource {
 public:
  explicit SqliteSource(const std::string& path)
      : connection_(path), snapshot_(connection_, sqlite::Transaction::Mode::Deferred) {}

  const std::string& location() const override { return connection_.path(); }
  std::uint64_t column_count(const Table& table) override { return schema_columns(connection_, table); }
  std::uint64_t count(const Table& table) override { return row_count(connection_, table); }

  void read(const Table& table, std::uint64_t batch,
            const std::function<void(std::vector<Row>&)>& take) override {
    auto query = connection_.prepare("SELECT " + column_list(table) + " FROM " +
                                     std::string(table.name) + " ORDER BY " +
                                     std::string(table.order_by));
    std::vector<Row> rows;
    rows.reserve(batch);
    while (query->step()) {
      Row row(table.columns.size());
      for (std::size_t i = 0; i < table.columns.size(); ++i) {
        const int c = static_cast<int>(i);
        Cell& cell = row[i];
        cell.null = query->is_null(c);
        switch (table.columns[i].type) {
          case Type::Integer:
            cell.integer = query->column_int64(c);
            break;
          case Type::Boolean:
            cell.integer = query->column_int64(c) != 0 ? 1 : 0;
            break;
          case Type::Real:
            if (!cell.null) cell.real = query->column_double_or_nan(c);
            break;
          case Type::Text:
            cell.text = query->column_text(c);
            break;
        }
      }
      rows.push_back(std::move(row));
      if (rows.size() >= batch) {
        take(rows);
        rows.clear();
      }
    }
    if (!rows.empty()) take(rows);
  }

 private:
  sqlite::Connection connection_;
  sqlite::Transaction snapshot_;  // the first read fixes the snapshot; rolled back at the end
};

class SqliteSink final : public RowSink {
 public:
  explicit SqliteSink(const std::string& path) : connection_(path), transaction_(connection_) {}

  const std::string& location() const override { return connection_.path(); }
  std::uint64_t column_count(const Table& table) override { return schema_columns(connection_, table); }
  std::uint64_t count(const Table& table) override { return row_count(connection_, table); }

  std::int64_t query_int(const std::string& sql) override {
    auto query = connection_.prepare(sql);
    query->step();
    return query->column_int64(0);
  }

  void insert(const Table& table, const std::vector<Row>& rows) override {
    std::string values;
    for (std::size_t i = 1; i <= table.columns.size(); ++i) {
      values += (i == 1 ? "?" : ", ?") + std::to_string(i);
    }
    auto statement = connection_.prepare("INSERT INTO " + std::string(table.name) + " (" +
                                         column_list(table) + ") VALUES (" + values + ")");
    for (const Row& row : rows) {
      for (std::size_t i = 0; i < row.size(); ++i) {
        const int index = static_cast<int>(i) + 1;
        const Cell& cell = row[i];
        if (cell.null) {
          statement->bind_null(index);
          continue;
        }
        switch (table.columns[i].type) {
          case Type::Integer:
          case Type::Boolean:
            statement->bind(index, cell.integer);
            break;
          case Type::Real:
            statement->bind(index, cell.real);
            break;
          case Type::Text:
            statement->bind(index, cell.text);
            break;
        }
      }
      statement->run();
      statement->reset();
    }
  }

  // SQLite gives a new row max(id) + 1: nothing to move.
  void commit() override { transaction_.commit(); }

 private:
  sqlite::Connection connection_;
  sqlite::Transaction transaction_;  // IMMEDIATE: the write lock from the start
};

}  // namespace

std::unique_ptr<RowSource> sqlite_source(const std::string& path) {
  return std::make_unique<SqliteSource>(path);
}

std::unique_ptr<RowSink> sqlite_sink(const std::string& path) {
  return std::make_unique<SqliteSink>(path);
}

}  // namespace floatarm::server::store::copy
