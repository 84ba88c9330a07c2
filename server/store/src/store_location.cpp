// What a `--db` value names: a SQLite file, or a PostgreSQL database in
// libpq's URI or keyword form (store.hpp, parse_store_location). Anything
// else that looks like a URI is refused, so a PostgreSQL URI in a build
// without PostgreSQL (or a typo in the scheme) never becomes a SQLite file in
// a folder named "postgresql:".
#include <algorithm>
#include <array>
#include <cctype>
#include <stdexcept>
#include <string>
#include <string_view>

#include "floatarm/server/store/store.hpp"

namespace floatarm::server::store {
namespace {

bool starts_with(std::string_view text, std::string_view prefix) {
  return text.substr(0, prefix.size()) == prefix;
}

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// libpq's connection keywords (PostgreSQL 15, "Parameter Key Words").
constexpr std::array<std::string_view, 32> kLibpqKeywords = {
    "host", "hostaddr", "port", "dbname", "user", "password", "passfile", "channel_binding",
    "connect_timeout", "client_encoding", "options", "application_name",
    "fallback_application_name", "keepalives", "keepalives_idle", "keepalives_interval",
    "keepalives_count", "tcp_user_timeout", "replication", "gssencmode", "sslmode",
    "requiressl", "sslcompression", "sslcert", "sslkey", "sslpassword", "sslrootcert",
    "sslcrl", "sslcrldir", "sslsni", "service", "target_session_attrs"};

// "host=db dbname=x": the first word is a libpq keyword followed by '='.
bool is_keyword_form(std::string_view text) {
  std::size_t start = 0;
  while (start < text.size() && std::isspace(static_cast<unsigned char>(text[start]))) ++start;
  std::size_t end = start;
  while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) || text[end] == '_')) ++end;
  std::size_t equals = end;
  while (equals < text.size() && text[equals] == ' ') ++equals;
  if (end == start || equals >= text.size() || text[equals] != '=') return false;
  const std::string keyword = lower(text.substr(start, end - start));
  return std::find(kLibpqKeywords.begin(), kLibpqKeywords.end(), keyword) != kLibpqKeywords.end();
}

// "scheme:" at the start, the scheme two characters or more (RFC 3986), so a
// drive letter or a file named "a:b" in a folder ("./a:b") is not one.
std::string uri_scheme(std::string_view text) {
  if (text.empty() || !std::isalpha(static_cast<unsigned char>(text[0]))) return "";
  std::size_t end = 1;
  while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) ||
                               text[end] == '+' || text[end] == '-' || text[end] == '.')) {
    ++end;
  }
  if (end < 2 || end >= text.size() || text[end] != ':') return "";
  return lower(text.substr(0, end));
}

// The URI's password ("user:secret@host", "?password=secret") as "***".
std::string redact_uri(std::string text) {
  // After "scheme://", or after "scheme:" when the "//" was forgotten
  // ("postgresql:u:secret@h/d" is refused, and its message must not show it).
  const std::size_t slashes = text.find("://");
  const std::size_t authority = slashes != std::string::npos ? slashes + 3 : text.find(':') + 1;
  if (authority != 0) {
    const std::size_t begin = authority;
    const std::size_t end = std::min(text.find_first_of("/?", begin), text.size());
    const std::size_t at = text.rfind('@', end == 0 ? 0 : end - 1);
    if (at != std::string::npos && at >= begin) {
      const std::size_t colon = text.find(':', begin);
      if (colon != std::string::npos && colon < at) text.replace(colon + 1, at - colon - 1, "***");
    }
  }
  for (const std::string_view key : {"?password=", "&password="}) {
    std::size_t at = lower(text).find(key);
    while (at != std::string::npos) {
      const std::size_t value = at + key.size();
      const std::size_t end = std::min(text.find('&', value), text.size());
      text.replace(value, end - value, "***");
      at = lower(text).find(key, value + 3);
    }
  }
  return text;
}

// The keyword form's "password=secret" or "password = 'a b'" as "password=***".
std::string redact_keywords(const std::string& text) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t at = lower(text).find("password", i);
    if (at == std::string::npos || (at > 0 && !std::isspace(static_cast<unsigned char>(text[at - 1])))) {
      if (at == std::string::npos) break;
      out += text.substr(i, at + 8 - i);
      i = at + 8;
      continue;
    }
    std::size_t j = at + 8;
    while (j < text.size() && text[j] == ' ') ++j;
    if (j >= text.size() || text[j] != '=') {
      out += text.substr(i, j - i);
      i = j;
      continue;
    }
    ++j;
    while (j < text.size() && text[j] == ' ') ++j;
    std::size_t end = j;
    if (end < text.size() && text[end] == '\'') {
      ++end;
      while (end < text.size() && text[end] != '\'') end += (text[end] == '\\') ? 2 : 1;
      end = std::min(end + 1, text.size());
    } else {
      while (end < text.size() && !std::isspace(static_cast<unsigned char>(text[end]))) ++end;
    }
    out += text.substr(i, at - i) + "password=***";
    i = end;
  }
  if (i < text.size()) out += text.substr(i);
  return out;
}

constexpr const char* kAcceptedForms =
    "use a file path (SQLite), postgresql://user@host:5432/name, or libpq's keyword form "
    "(\"host=... dbname=...\")";

}  // namespace

StoreLocation parse_store_location(const std::string& location) {
  if (location.empty()) throw std::invalid_argument("--db: empty; " + std::string(kAcceptedForms));
  StoreLocation parsed;
  parsed.text = location;
  const std::string scheme = uri_scheme(location);
  if (scheme == "postgresql" || scheme == "postgres") {
    parsed.kind = StoreLocation::Kind::Postgresql;
    parsed.redacted = redact_uri(location);
    if (!starts_with(lower(location), scheme + "://")) {
      throw std::invalid_argument("--db: '" + parsed.redacted + "' is not a URI (expected " +
                                  scheme + "://...); " + kAcceptedForms);
    }
  } else if (!scheme.empty()) {
    throw std::invalid_argument("--db: '" + redact_uri(location) + "' has the scheme '" + scheme +
                                ":', which floatarm does not store to; " + kAcceptedForms);
  } else if (is_keyword_form(location)) {
    parsed.kind = StoreLocation::Kind::Postgresql;
    parsed.redacted = redact_keywords(location);
  } else {
    parsed.kind = StoreLocation::Kind::SqliteFile;
    parsed.redacted = location;
    return parsed;
  }
  if (!postgresql_supported()) {
    throw std::invalid_argument("--db: '" + parsed.redacted +
                                "' names a PostgreSQL database, and this build of floatarm has no "
                                "PostgreSQL backend (configure with FLOATARM_WITH_POSTGRESQL=ON)");
  }
  return parsed;
}

}  // namespace floatarm::server::store
