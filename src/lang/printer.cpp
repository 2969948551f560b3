#include "lang/printer.h"

namespace chop::lang {

void append_term(std::string& out, const TermStore& ts, TermId t) {
  const TermNode& n = ts.node(t);
  switch (n.kind) {
    case TermKind::NIL: out += "NIL"; return;
    case TermKind::SYMBOL: out += ts.symbols().name(n.a); return;
    case TermKind::NUMBER: out += format_number(n.num); return;
    case TermKind::VAR: out += "VAR" + std::to_string(n.a); return;
    case TermKind::CALL:
      out += "(call ";
      out += ts.symbols().name(n.a);
      for (TermId l = n.b; ts.kind(l) == TermKind::CONS; l = ts.tail(l)) {
        out += ' ';
        append_term(out, ts, ts.head(l));
      }
      out += ')';
      return;
    case TermKind::CONS: {
      out += '(';
      bool first = true;
      TermId l = t;
      while (ts.kind(l) == TermKind::CONS) {
        if (!first) out += ' ';
        first = false;
        append_term(out, ts, ts.head(l));
        l = ts.tail(l);
      }
      if (l != TermStore::kNil) {
        out += " . ";
        append_term(out, ts, l);
      }
      out += ')';
      return;
    }
  }
}

std::string term_text(const TermStore& terms, TermId t) {
  std::string out;
  append_term(out, terms, t);
  return out;
}

}  // namespace chop::lang
