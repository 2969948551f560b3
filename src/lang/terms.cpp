#include "lang/terms.h"

#include <charconv>
#include <cmath>
#include <cstring>

namespace chop::lang {

SymbolId SymbolTable::intern(std::string_view name) {
  auto it = ids_.find(std::string(name));
  if (it != ids_.end()) return it->second;
  auto id = static_cast<SymbolId>(names_.size());
  names_.emplace_back(name);
  ids_.emplace(names_.back(), id);
  return id;
}

SymbolId SymbolTable::find(std::string_view name) const {
  auto it = ids_.find(std::string(name));
  return it == ids_.end() ? UINT32_MAX : it->second;
}

TermStore::TermStore() {
  nodes_.push_back({TermKind::NIL, true, 0, 0, 0.0});
  index_.emplace(Key{TermKind::NIL, 0, 0, 0}, kNil);
}

TermId TermStore::intern(const TermNode& n) {
  uint64_t bits = 0;
  if (n.kind == TermKind::NUMBER) {
    double v = n.num == 0.0 ? 0.0 : n.num;  // -0.0 and 0.0 are one number
    std::memcpy(&bits, &v, sizeof bits);
  }
  Key key{n.kind, n.a, n.b, bits};
  auto [it, inserted] = index_.try_emplace(key, static_cast<TermId>(nodes_.size()));
  if (inserted) nodes_.push_back(n);
  return it->second;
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
