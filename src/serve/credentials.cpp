#include "serve/credentials.h"

#include <fcntl.h>
#include <openssl/crypto.h>
#include <openssl/sha.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "serve/positioned.h"

namespace chop::serve {

namespace {

constexpr std::string_view HASH_PREFIX = "sha256:";
constexpr std::size_t MIN_TOKEN = 16;
constexpr std::size_t MAX_NAME = 64;

bool is_blank(char c) { return c == ' ' || c == '\t'; }

bool is_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.' || c == '@';
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// One whitespace-separated field of a line, with its offset in the file's text.
struct Field {
  std::string_view text;
  std::size_t offset = 0;
};

std::vector<Field> fields_of(std::string_view line, std::size_t line_offset) {
  std::vector<Field> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    if (i == line.size()) break;
    std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    out.push_back({line.substr(start, i - start), line_offset + start});
  }
  return out;
}

std::string shown(std::string_view s) {
  std::string out(s.substr(0, 40));
  return "'" + out + (s.size() > 40 ? "...'" : "'");
}

std::string name_problem(std::string_view name) {
  if (name.empty()) return "an empty name";
  if (name.size() > MAX_NAME) return "a name of " + std::to_string(name.size()) + " characters (at most " + std::to_string(MAX_NAME) + ")";
  for (char c : name)
    if (!is_name_char(c)) return "the character '" + std::string(1, c) + "' in the name " + shown(name);
  return "";
}

const char* const ROLES_TEXT = "robot, caregiver, viewer or admin";

// The digest a line's secret field stands for: the hash it spells, or the hash of the
// token it holds in clear (with a warning).
Digest secret_digest(const std::string& file, const std::string& text, const Field& f, std::vector<Diagnostic>& warnings) {
  std::string_view s = f.text;
  if (s.substr(0, HASH_PREFIX.size()) == HASH_PREFIX) {
    std::string_view digits = s.substr(HASH_PREFIX.size());
    Digest d{};
    for (std::size_t i = 0; i < digits.size() && i < 64; ++i)
      if (hex_value(digits[i]) < 0)
        throw_at(file, text, f.offset + HASH_PREFIX.size() + i, "expected a hex digit of the SHA-256, found '" + std::string(1, digits[i]) + "'");
    if (digits.size() != 64)
      throw_at(file, text, f.offset + HASH_PREFIX.size(),
               "expected 64 hex digits after 'sha256:' (the SHA-256 of the token), found " + std::to_string(digits.size()));
    for (std::size_t i = 0; i < 32; ++i) d[i] = static_cast<unsigned char>(hex_value(digits[2 * i]) * 16 + hex_value(digits[2 * i + 1]));
    return d;
  }
  if (s.size() < MIN_TOKEN)
    throw_at(file, text, f.offset,
             "expected 'sha256:' and the 64 hex digits of the token's SHA-256 (or a token of 16 characters or more), found " + shown(s));
  Diagnostic w = diagnostic_at(file, text, f.offset,
                               "a token in clear: write its hash '" + hashed_secret(s) + "' in its place, so that a leaked file does not give it away",
                               "warning");
  warnings.push_back(w);
  return sha256(s);
}

}  // namespace

const char* role_name(Role role) {
  switch (role) {
    case Role::ROBOT: return "robot";
    case Role::CAREGIVER: return "caregiver";
    case Role::VIEWER: return "viewer";
    case Role::ADMIN: return "admin";
  }
  return "?";
}

std::optional<Role> role_named(std::string_view name) {
  for (Role r : {Role::ROBOT, Role::CAREGIVER, Role::VIEWER, Role::ADMIN})
    if (name == role_name(r)) return r;
  return std::nullopt;
}

Digest sha256(std::string_view data) {
  Digest d{};
  SHA256(reinterpret_cast<const unsigned char*>(data.data()), data.size(), d.data());
  return d;
}

std::string hex(const Digest& d) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned char c : d) {
    out += digits[c >> 4];
    out += digits[c & 15];
  }
  return out;
}

std::string hashed_secret(std::string_view token) { return std::string(HASH_PREFIX) + hex(sha256(token)); }

void Credentials::add(Credential c) {
  for (const Credential& other : list_)
    if (other.digest == c.digest)
      throw std::invalid_argument("the same token as the credential of " + other.origin + " (" + role_name(other.role) + " " + other.name +
                                  "): each token is one credential");
  list_.push_back(std::move(c));
}

const Credential* Credentials::find(std::string_view token) const {
  if (token.empty()) return nullptr;
  const Digest given = sha256(token);
  const Credential* found = nullptr;
  for (const Credential& c : list_)
    if (CRYPTO_memcmp(given.data(), c.digest.data(), given.size()) == 0) found = &c;
  return found;
}

Credentials parse_tokens(const std::string& file, const std::string& text, std::vector<Diagnostic>& warnings) {
  Credentials out;
  std::size_t line_start = 0;
  for (int line_no = 1; line_start < text.size(); ++line_no) {
    std::size_t end = text.find('\n', line_start);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + line_start, end - line_start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::vector<Field> f = fields_of(line, line_start);
    const std::size_t eol = line_start + line.size();
    line_start = end + 1;
    if (f.empty() || f[0].text[0] == '#') continue;
    std::optional<Role> role = role_named(f[0].text);
    if (!role) throw_at(file, text, f[0].offset, std::string("expected a role (") + ROLES_TEXT + "), found " + shown(f[0].text));
    if (f.size() < 2) throw_at(file, text, eol, "expected the credential's name after its role (a line is 'ROLE NAME TOKEN'), found the end of the line");
    if (std::string p = name_problem(f[1].text); !p.empty())
      throw_at(file, text, f[1].offset, "expected a name of letters, digits and '_', '-', '.', '@' (at most 64), found " + p);
    if (f.size() < 3)
      throw_at(file, text, eol, "expected the token's hash ('sha256:' and 64 hex digits) after the name, found the end of the line");
    if (f.size() > 3 && f[3].text[0] != '#')
      throw_at(file, text, f[3].offset, "expected the end of the line after the token (or a '#' comment), found " + shown(f[3].text));
    Credential c;
    c.role = *role;
    c.name = std::string(f[1].text);
    c.digest = secret_digest(file, text, f[2], warnings);
    c.origin = file + ":" + std::to_string(line_no);
    try {
      out.add(std::move(c));
    } catch (const std::invalid_argument& e) {
      throw_at(file, text, f[2].offset, e.what());
    }
  }
  return out;
}

Credentials read_tokens_file(const std::string& path, std::vector<Diagnostic>& warnings) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(call_error("cannot read the tokens file '" + path + "': " + std::strerror(errno)));
  std::stringstream text;
  text << in.rdbuf();
  return parse_tokens(path, text.str(), warnings);
}

std::string random_hex(std::size_t bytes) {
  std::ifstream in("/dev/urandom", std::ios::binary);
  std::string raw(bytes, '\0');
  if (!in.read(raw.data(), static_cast<std::streamsize>(bytes))) throw std::runtime_error("cannot read /dev/urandom");
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned char c : raw) {
    out += digits[c >> 4];
    out += digits[c & 15];
  }
  return out;
}

NewCredential new_credential(Role role, const std::string& name) {
  if (std::string p = name_problem(name); !p.empty())
    throw Error(call_error("expected a name of letters, digits and '_', '-', '.', '@' (at most 64), found " + p));
  NewCredential c;
  c.token = random_hex(32);
  c.line = std::string(role_name(role)) + " " + name + " " + hashed_secret(c.token);
  return c;
}

void append_credential(const std::string& path, const std::string& line) {
  std::string existing;
  if (std::ifstream in(path, std::ios::binary); in) {
    std::stringstream text;
    text << in.rdbuf();
    existing = text.str();
    std::vector<Diagnostic> ignored;
    parse_tokens(path, existing + (!existing.empty() && existing.back() != '\n' ? "\n" : "") + line + "\n", ignored);  // the file as it will be: nothing appended to a bad one
  }
  std::string out = (!existing.empty() && existing.back() != '\n' ? "\n" : "") + line + "\n";
  int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0600);
  if (fd < 0) throw std::runtime_error("cannot open the tokens file '" + path + "': " + std::strerror(errno));
  bool ok = ::write(fd, out.data(), out.size()) == static_cast<ssize_t>(out.size());
  ok = ::fsync(fd) == 0 && ok;
  ok = ::close(fd) == 0 && ok;
  if (!ok) throw std::runtime_error("cannot write the tokens file '" + path + "'");
}

}  // namespace chop::serve
