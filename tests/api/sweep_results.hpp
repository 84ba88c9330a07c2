#pragma once
// Reading a sweep back through the API: its counts and every result, page by
// page (the durability tests and the multi-process tests of tests/scale).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "server_process.hpp"

namespace floatarm::apitest {

inline int count_of(const Json& sweep, const char* state) { return sweep.at("counts").at(state).get<int>(); }

inline int done_of(const Json& sweep) {
  return count_of(sweep, "succeeded") + count_of(sweep, "failed") + count_of(sweep, "cancelled");
}

// queued + running + done: the total when the counters are consistent.
inline int counted_of(const Json& sweep) {
  return count_of(sweep, "queued") + count_of(sweep, "running") + done_of(sweep);
}

// Every result of a sweep, page by page (100 a page).
inline std::vector<Json> all_results(Api& http, const std::string& url, int total) {
  std::vector<Json> items;
  for (int offset = 0; offset < total + 100; offset += 100) {
    const Reply page = http.get(url + "/results?limit=100&offset=" + std::to_string(offset));
    EXPECT_EQ(page.status, 200) << page.describe();
    if (page.status != 200) break;
    Json p = page.json();
    EXPECT_EQ(p["total"], total);
    for (Json& item : p["items"]) items.push_back(item);
    if (p["items"].empty()) break;
  }
  return items;
}

}  // namespace floatarm::apitest
