// Who may call `chop serve`: credentials (a role, a name, the SHA-256 of a token) read
// from the tokens file (`--tokens FILE`), the check of a presented token against them,
// and new credentials (`chop serve --new-credential ROLE NAME`). See docs/serve.md.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "chop/chop.h"

namespace chop::serve {

enum class Role { ROBOT, CAREGIVER, VIEWER, ADMIN };

const char* role_name(Role role);
std::optional<Role> role_named(std::string_view name);

using Digest = std::array<unsigned char, 32>;  // SHA-256

struct Credential {
  Role role = Role::VIEWER;
  std::string name;
  Digest digest{};     // of the token; the token itself is never kept
  std::string origin;  // where it was read: "FILE:LINE", or "--token-file FILE"
};

class Credentials {
public:
  // Throws std::invalid_argument when another credential has the same token.
  void add(Credential c);
  // The credential whose token `token` is, or nullptr. The token is hashed once and its
  // digest compared with every credential's in constant time, without stopping at a
  // match: the time taken tells nothing of the tokens.
  const Credential* find(std::string_view token) const;
  bool empty() const { return list_.empty(); }
  const std::vector<Credential>& all() const { return list_; }

private:
  std::vector<Credential> list_;
};

Digest sha256(std::string_view data);
std::string hex(const Digest& d);

// The secret field of a tokens file line for this token: "sha256:" and 64 hex digits.
std::string hashed_secret(std::string_view token);

// The tokens file: one credential per line, `ROLE NAME SECRET`, separated by spaces or
// tabs. ROLE is robot, caregiver, viewer or admin; NAME is letters, digits and `_.-@`
// (at most 64); SECRET is `sha256:` and the 64 hex digits of the token's SHA-256, or the
// token itself (16 characters or more without spaces; a warning says to store its hash).
// Blank lines and lines whose first non-blank character is '#' are skipped. Throws
// chop::Error at the first bad line (FILE:LINE:COL); warnings are appended to `warnings`.
Credentials parse_tokens(const std::string& file, const std::string& text, std::vector<Diagnostic>& warnings);
Credentials read_tokens_file(const std::string& path, std::vector<Diagnostic>& warnings);

// `bytes` random bytes from /dev/urandom, as hex. Throws std::runtime_error.
std::string random_hex(std::size_t bytes);

struct NewCredential {
  std::string token;  // 32 random bytes as 64 hex digits: shown once, stored nowhere
  std::string line;   // "ROLE NAME sha256:...", for the tokens file
};
// Throws chop::Error for a name the tokens file would refuse.
NewCredential new_credential(Role role, const std::string& name);

// Appends `line` to the tokens file `path`, created with mode 0600 when missing. An
// existing file must read as a tokens file (chop::Error otherwise, nothing appended).
// Throws std::runtime_error when the file cannot be written.
void append_credential(const std::string& path, const std::string& line);

}  // namespace chop::serve
