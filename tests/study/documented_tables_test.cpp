// docs/study.md and docs/sweep-format.md repeat the study tables for their
// readers (the coefficients with the paper's values and default bounds, the
// lists of names): these checks keep those copies equal to the tables.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "floatarm/study/coefficients.hpp"
#include "floatarm/study/optimizer_spec.hpp"

namespace floatarm::study {
namespace {

std::string read_doc(const std::string& name) {
  std::ifstream in(std::string(FLOATARM_DOCS_DIR) + "/" + name, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The cells of a markdown table row ("| a | b |" -> {"a", "b"}), trimmed.
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line.substr(line.find('|') + 1));
  while (std::getline(in, cell, '|')) {
    const auto first = cell.find_first_not_of(' ');
    const auto last = cell.find_last_not_of(' ');
    out.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
  }
  if (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

// The row of `doc` whose first cell is `head`.
std::vector<std::string> row(const std::string& doc, const std::string& head) {
  std::istringstream in(doc);
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("|") && !cells(line).empty() && cells(line)[0] == head) return cells(line);
  }
  return {};
}

// "−0.002" (a typographic minus) or "2.0" as a number.
double number(std::string text) {
  const std::string minus = "−";
  if (text.starts_with(minus)) text.replace(0, minus.size(), "-");
  return std::strtod(text.c_str(), nullptr);
}

template <class Table>
std::string joined_names(const Table& table) {
  std::string out;
  for (const auto& r : table) {
    if (!out.empty()) out += ", ";
    out += r.name;
  }
  return out;
}

// Every list in `doc` that starts with the table's first three names lists it whole.
void expect_whole_lists(const std::string& doc, const std::string& list, const std::string& name) {
  std::size_t end = 0;
  for (int names = 0; names < 3; ++names) end = list.find(',', end + 1);  // three names
  const std::string start = list.substr(0, end);
  std::size_t found = 0;
  for (std::size_t at = doc.find(start); at != std::string::npos; at = doc.find(start, at + 1)) {
    ++found;
    EXPECT_EQ(doc.compare(at, list.size(), list), 0)
        << name << ": " << doc.substr(at, list.size() + 20) << "\nis not\n"
        << list;
  }
  EXPECT_GT(found, 0u) << name << " lists no " << start;
}

TEST(DocumentedTables, StudyMdHasTheCoefficientTable) {
  const std::string doc = read_doc("study.md");
  ASSERT_FALSE(doc.empty());
  const std::vector<std::string> names = row(doc, "");
  const std::vector<std::string> paper = row(doc, "paper");
  const std::vector<std::string> lower = row(doc, "lower");
  const std::vector<std::string> upper = row(doc, "upper");
  ASSERT_EQ(names.size(), kCoefficientTable.size() + 1);
  ASSERT_EQ(paper.size(), names.size());
  ASSERT_EQ(lower.size(), names.size());
  ASSERT_EQ(upper.size(), names.size());
  for (std::size_t i = 0; i < kCoefficientTable.size(); ++i) {
    const CoefficientInfo& c = kCoefficientTable[i];
    EXPECT_EQ(names[i + 1], c.name);
    EXPECT_EQ(number(paper[i + 1]), paper_value(c.coefficient)) << c.name;
    EXPECT_EQ(number(lower[i + 1]), c.default_bounds.lower) << c.name;
    EXPECT_EQ(number(upper[i + 1]), c.default_bounds.upper) << c.name;
  }
}

TEST(DocumentedTables, TheListsOfNamesAreTheTables) {
  for (const char* name : {"study.md", "sweep-format.md"}) {
    expect_whole_lists(read_doc(name), joined_names(kCoefficientTable), name);
  }
  expect_whole_lists(read_doc("sweep-format.md"), joined_names(kAlgorithmTable), "sweep-format.md");
  // docs/study.md names each algorithm, the local ones before "Global:".
  const std::string doc = read_doc("study.md");
  const std::size_t global = doc.find("Global: `");
  ASSERT_NE(global, std::string::npos);
  for (const AlgorithmInfo& a : kAlgorithmTable) {
    std::string quoted = "`";
    quoted.append(a.name).append("`");
    const std::size_t at = doc.find(quoted, doc.find("Local: `"));
    ASSERT_NE(at, std::string::npos) << a.name;
    EXPECT_EQ(at > global, a.global) << a.name;
  }
}

}  // namespace
}  // namespace floatarm::study
