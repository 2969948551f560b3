#include "lang/terms.h"

#include <charconv>
#include <cmath>
#include <cstring>

namespace chop::lang {

namespace {
constexpr uint32_t kFree = UINT32_MAX;
uint64_t name_hash(std::string_view s) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h ^ (h >> 29);
}
}  // namespace

SymbolId SymbolTable::intern(std::string_view name) {
  if ((names_.size() + 1) * 2 > slots_.size()) grow();
  std::size_t mask = slots_.size() - 1;
  for (std::size_t i = name_hash(name) & mask;; i = (i + 1) & mask) {
    if (slots_[i] == kFree) {
      auto id = static_cast<SymbolId>(names_.size());
      names_.emplace_back(name);
      slots_[i] = id;
      return id;
    }
    if (names_[slots_[i]] == name) return slots_[i];
  }
}

SymbolId SymbolTable::find(std::string_view name) const {
  if (slots_.empty()) return UINT32_MAX;
  std::size_t mask = slots_.size() - 1;
  for (std::size_t i = name_hash(name) & mask;; i = (i + 1) & mask) {
    if (slots_[i] == kFree) return UINT32_MAX;
    if (names_[slots_[i]] == name) return slots_[i];
  }
}

void SymbolTable::grow() {
  std::size_t size = slots_.empty() ? 256 : slots_.size() * 2;
  slots_.assign(size, kFree);
  std::size_t mask = size - 1;
  for (SymbolId id = 0; id < names_.size(); ++id) {
    std::size_t i = name_hash(names_[id]) & mask;
    while (slots_[i] != kFree) i = (i + 1) & mask;
    slots_[i] = id;
  }
}

void TermStore::reserve(std::size_t n) {
  nodes_.reserve(nodes_.size() + n);
  while ((index_used_ + n) * 2 > index_.size()) grow_index();
}

namespace {
constexpr TermId kEmpty = UINT32_MAX;
}

TermStore::TermStore() {
  nodes_.push_back({TermKind::NIL, true, 0, 0, 0.0});
  index_.assign(1024, kEmpty);
  index_[hash_of(kNil) & (index_.size() - 1)] = kNil;
  index_used_ = 1;
}

uint64_t TermStore::number_bits(double v) {
  if (v == 0.0) v = 0.0;  // -0.0 and 0.0 are one number
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
}

uint64_t TermStore::hash_of(TermKind kind, uint32_t a, uint32_t b, uint64_t bits) {
  uint64_t h = (static_cast<uint64_t>(a) << 32 | b) * 0x9E3779B97F4A7C15ull;
  h ^= (bits + static_cast<uint64_t>(kind)) * 0xC2B2AE3D27D4EB4Full;
  return h ^ (h >> 31);
}

uint64_t TermStore::hash_of(TermId t) const {
  const TermNode& n = nodes_[t];
  return hash_of(n.kind, n.a, n.b, n.kind == TermKind::NUMBER ? number_bits(n.num) : 0);
}

void TermStore::grow_index() {
  std::vector<TermId> old = std::move(index_);
  index_.assign(old.size() * 2, kEmpty);
  std::size_t mask = index_.size() - 1;
  for (TermId t : old) {
    if (t == kEmpty) continue;
    std::size_t i = hash_of(t) & mask;
    while (index_[i] != kEmpty) i = (i + 1) & mask;
    index_[i] = t;
  }
}

TermId TermStore::intern(const TermNode& n) {
  uint64_t bits = n.kind == TermKind::NUMBER ? number_bits(n.num) : 0;
  std::size_t mask = index_.size() - 1;
  for (std::size_t i = hash_of(n.kind, n.a, n.b, bits) & mask;; i = (i + 1) & mask) {
    TermId t = index_[i];
    if (t == kEmpty) {
      TermId id = static_cast<TermId>(nodes_.size());
      nodes_.push_back(n);
      if (n.kind == TermKind::NUMBER && n.num == 0.0) nodes_.back().num = 0.0;
      index_[i] = id;
      if (++index_used_ * 2 > index_.size()) grow_index();
      return id;
    }
    const TermNode& m = nodes_[t];
    if (m.kind == n.kind && m.a == n.a && m.b == n.b && (n.kind != TermKind::NUMBER || number_bits(m.num) == bits)) return t;
  }
}

TermId TermStore::symbol(SymbolId s) {
  if (s < symbol_terms_.size() && symbol_terms_[s] != 0) return symbol_terms_[s];
  TermId t = intern({TermKind::SYMBOL, true, s, 0, 0.0});
  if (s >= symbol_terms_.size()) symbol_terms_.resize(s + 1, 0);
  symbol_terms_[s] = t;
  return t;
}

TermId TermStore::number(double v) { return intern({TermKind::NUMBER, true, 0, 0, v == 0.0 ? 0.0 : v}); }

TermId TermStore::cons(TermId head, TermId tail) {
  return intern({TermKind::CONS, nodes_[head].ground && nodes_[tail].ground, head, tail, 0.0});
}

TermId TermStore::var(uint32_t index) {
  if (index < var_terms_.size() && var_terms_[index] != 0) return var_terms_[index];
  TermId t = intern({TermKind::VAR, false, index, 0, 0.0});
  if (index >= var_terms_.size()) var_terms_.resize(index + 1, 0);
  var_terms_[index] = t;
  return t;
}

TermId TermStore::call(SymbolId function, TermId args) {
  return intern({TermKind::CALL, false, function, args, 0.0});  // never "ground": it must be evaluated
}

TermId TermStore::list(const std::vector<TermId>& items, TermId tail) {
  TermId t = tail;
  for (auto it = items.rbegin(); it != items.rend(); ++it) t = cons(*it, t);
  return t;
}

std::vector<TermId> TermStore::elements(TermId list, TermId* tail) const {
  std::vector<TermId> out;
  while (nodes_[list].kind == TermKind::CONS) {
    out.push_back(nodes_[list].a);
    list = nodes_[list].b;
  }
  if (tail) *tail = list;
  return out;
}

std::string format_number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  if (v == 0.0) return std::signbit(v) ? "-0.0" : "0.0";
  // Shortest digits that read back to the same double, as Java prints them.
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  std::string sci(buf, res.ptr);  // d[.ddd]e[+-]xx
  bool negative = sci[0] == '-';
  if (negative) sci.erase(0, 1);
  auto epos = sci.find('e');
  std::string mantissa = sci.substr(0, epos);
  int exponent = std::stoi(sci.substr(epos + 1));
  std::string digits;
  for (char c : mantissa)
    if (c != '.') digits += c;
  std::string out = negative ? "-" : "";
  double mag = std::fabs(v);
  if (mag >= 1e-3 && mag < 1e7) {
    if (exponent >= 0) {
      std::string intpart = digits.substr(0, std::min<std::size_t>(digits.size(), exponent + 1));
      while (intpart.size() < static_cast<std::size_t>(exponent + 1)) intpart += '0';
      std::string frac = digits.size() > static_cast<std::size_t>(exponent + 1) ? digits.substr(exponent + 1) : "0";
      out += intpart + "." + frac;
    } else {
      out += "0." + std::string(static_cast<std::size_t>(-exponent - 1), '0') + digits;
    }
  } else {
    out += digits.substr(0, 1) + "." + (digits.size() > 1 ? digits.substr(1) : "0") + "E" + std::to_string(exponent);
  }
  return out;
}

}  // namespace chop::lang
