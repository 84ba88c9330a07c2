#include "input_output.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include "errors.hpp"
#include "floatarm/server/codec/json_text.hpp"

namespace floatarm::server::cli {
namespace {

std::string display_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

}  // namespace

std::string read_text(const std::string& path) {
  if (path == "-") {
    return std::string(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  }
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw InputError("cannot read " + path + ": is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read " + path + ": " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError("cannot read " + path + ": " + std::strerror(errno));
  return text.str();
}

codec::Json read_json(const std::string& path) {
  const std::string text = read_text(path);
  try {
    return codec::parse_json(text);
  } catch (const codec::ParseError& e) {
    throw InputError(display_name(path) + ": " + e.what());
  }
}

void write_text(const std::optional<std::string>& path, const std::string& text) {
  if (!path) {
    std::cout << text << std::flush;
    return;
  }
  std::ofstream out(*path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError("cannot write " + *path + ": " + std::strerror(errno));
  out << text;
  out.flush();
  if (!out) throw InputError("cannot write " + *path + ": " + std::strerror(errno));
}

}  // namespace floatarm::server::cli
