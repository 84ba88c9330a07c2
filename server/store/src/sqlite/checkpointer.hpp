#pragma once
// Moves the WAL's pages into the database file from a thread of its own.
// SQLite's automatic checkpoint runs inside whichever COMMIT crosses the
// threshold, and with synchronous=NORMAL a checkpoint is where the fsync
// happens: on a slow disk that one request waited 100–200 ms. Here every
// connection has wal_autocheckpoint=0, and this thread runs a PASSIVE
// checkpoint (it never blocks a writer or a reader) a few times a second, and
// a TRUNCATE one when the store closes, so the WAL file does not stay large.
// A crash in between loses nothing: what is in the WAL is committed.

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace floatarm::server::store {

class Checkpointer {
 public:
  explicit Checkpointer(std::string path);
  ~Checkpointer();
  Checkpointer(const Checkpointer&) = delete;
  Checkpointer& operator=(const Checkpointer&) = delete;

 private:
  static constexpr std::chrono::milliseconds kPeriod{250};
  void run();

  std::string path_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace floatarm::server::store
