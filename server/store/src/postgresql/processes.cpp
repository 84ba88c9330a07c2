// The registry of processes that claim work. A unit is held by process P
// while it is running under a worker named "P#k" (rows.hpp, ProcessInfo).
#include <string>

#include "store_impl.hpp"

namespace floatarm::server::store {
namespace {

// Units of `table` running under one of the process's workers: a prefix
// test on the worker (not LIKE, whose '_' and '%' a host name may hold).
std::string held_count_sql(const char* table) {
  return std::string("(SELECT COUNT(*) FROM ") + table +
         " u WHERE u.state = 'running' AND left(u.worker, length(p.id) + 1) = p.id || '#')";
}

}  // namespace

void PostgresStore::register_process(const ProcessInfo& process) {
  impl_->run([&](pg::Connection& connection) {
    // A new row, or the row again after a reconnect (its stop undone).
    connection.exec(
        "INSERT INTO processes (id, host, pid, started_ms, role, threads, version, heartbeat_ms) "
        "VALUES ($1, $2, $3::bigint, $4::bigint, $5, $6::int, $7, " FLOATARM_PG_NOW_MS ") "
        "ON CONFLICT (id) DO UPDATE SET host = EXCLUDED.host, pid = EXCLUDED.pid, "
        "started_ms = EXCLUDED.started_ms, role = EXCLUDED.role, threads = EXCLUDED.threads, "
        "version = EXCLUDED.version, heartbeat_ms = EXCLUDED.heartbeat_ms, stopped_ms = 0",
        pg::Params()
            .add(process.id)
            .add(process.host)
            .add(process.pid)
            .add(std::int64_t{process.started_ms})
            .add(process.role)
            .add(static_cast<std::int64_t>(process.threads))
            .add(process.version));
  });
}

void PostgresStore::unregister_process(const std::string& process_id) {
  impl_->run([&](pg::Connection& connection) {
    connection.exec("UPDATE processes SET stopped_ms = " FLOATARM_PG_NOW_MS " WHERE id = $1",
                    pg::Params().add(process_id));
  });
}

std::vector<ProcessRow> PostgresStore::processes(bool include_stopped) {
  return impl_->run([&](pg::Connection& connection) {
    const pg::Result found = connection.exec(
        "SELECT id, host, pid, started_ms, role, threads, version, heartbeat_ms, stopped_ms, " +
            held_count_sql("jobs") + ", " + held_count_sql("sweep_points") + ", " +
            held_count_sql("studies") +
            " FROM processes p WHERE $1::boolean OR stopped_ms = 0 "
            "ORDER BY started_ms DESC, id DESC",
        pg::Params().add(include_stopped));
    std::vector<ProcessRow> rows;
    for (int i = 0; i < found.rows(); ++i) {
      ProcessRow row;
      row.id = found.text(i, 0);
      row.host = found.text(i, 1);
      row.pid = found.int64(i, 2);
      row.started_ms = found.int64(i, 3);
      row.role = found.text(i, 4);
      row.threads = static_cast<unsigned>(found.int64(i, 5));
      row.version = found.text(i, 6);
      row.heartbeat_ms = found.int64(i, 7);
      row.stopped_ms = found.int64(i, 8);
      row.jobs_held = found.uint64(i, 9);
      row.points_held = found.uint64(i, 10);
      row.studies_held = found.uint64(i, 11);
      rows.push_back(std::move(row));
    }
    return rows;
  });
}

}  // namespace floatarm::server::store
