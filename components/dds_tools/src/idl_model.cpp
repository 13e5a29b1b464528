#include "dtr/tools/idl_model.hpp"

#include <cctype>
#include <charconv>
#include <limits>
#include <system_error>
#include <map>

namespace dtr::tools {

const char* primitive_name(Primitive p) noexcept {
  switch (p) {
    case Primitive::boolean: return "boolean";
    case Primitive::octet: return "octet";
    case Primitive::char8: return "char";
    case Primitive::int8: return "int8";
    case Primitive::uint8: return "uint8";
    case Primitive::int16: return "short";
    case Primitive::uint16: return "unsigned short";
    case Primitive::int32: return "long";
    case Primitive::uint32: return "unsigned long";
    case Primitive::int64: return "long long";
    case Primitive::uint64: return "unsigned long long";
    case Primitive::float32: return "float";
    case Primitive::float64: return "double";
    case Primitive::string: return "string";
  }
  return "?";
}

namespace {

struct Tok {
  enum Kind { ident, number, literal, punct, end } kind = end;
  std::string text;
  std::size_t begin = 0;
  std::size_t finish = 0;
  int line = 1;
};

class Lexer {
 public:
  Lexer(const std::string& t, const std::string& src) : t_(t), src_(src) {}

  std::vector<Tok> run() {
    std::vector<Tok> out;
    for (;;) {
      skip();
      Tok k;
      k.begin = p_;
      k.line = line_;
      if (p_ >= t_.size()) {
        k.kind = Tok::end;
        k.finish = p_;
        out.push_back(k);
        return out;
      }
      const char c = t_[p_];
      if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        while (p_ < t_.size() && (std::isalnum(static_cast<unsigned char>(t_[p_])) || t_[p_] == '_')) ++p_;
        k.kind = Tok::ident;
      } else if (std::isdigit(static_cast<unsigned char>(c)) ||
                 (c == '.' && p_ + 1 < t_.size() && std::isdigit(static_cast<unsigned char>(t_[p_ + 1])))) {
        while (p_ < t_.size() && (std::isalnum(static_cast<unsigned char>(t_[p_])) || t_[p_] == '.' ||
                                  ((t_[p_] == '-' || t_[p_] == '+') && (t_[p_ - 1] == 'e' || t_[p_ - 1] == 'E')))) {
          ++p_;
        }
        k.kind = Tok::number;
      } else if (c == '"' || c == '\'') {
        ++p_;
        while (p_ < t_.size() && t_[p_] != c) {
          if (t_[p_] == '\\') ++p_;
          if (t_[p_] == '\n') ++line_;
          ++p_;
        }
        if (p_ >= t_.size()) throw IdlError(src_ + ":" + std::to_string(k.line) + ": unterminated literal");
        ++p_;
        k.kind = Tok::literal;
      } else if (c == ':' && p_ + 1 < t_.size() && t_[p_ + 1] == ':') {
        p_ += 2;
        k.kind = Tok::punct;
      } else if (c == '<' && p_ + 1 < t_.size() && t_[p_ + 1] == '<') {
        p_ += 2;
        k.kind = Tok::punct;
      } else if (c == '>' && p_ + 1 < t_.size() && t_[p_ + 1] == '>') {
        p_ += 2;
        k.kind = Tok::punct;
      } else {
        ++p_;
        k.kind = Tok::punct;
      }
      k.finish = p_;
      k.text = t_.substr(k.begin, p_ - k.begin);
      out.push_back(k);
    }
  }

 private:
  void skip() {
    while (p_ < t_.size()) {
      const char c = t_[p_];
      if (c == '\n') {
        ++line_;
        ++p_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++p_;
      } else if (c == '/' && p_ + 1 < t_.size() && t_[p_ + 1] == '/') {
        while (p_ < t_.size() && t_[p_] != '\n') ++p_;
      } else if (c == '/' && p_ + 1 < t_.size() && t_[p_ + 1] == '*') {
        const int at = line_;
        p_ += 2;
        while (p_ + 1 < t_.size() && !(t_[p_] == '*' && t_[p_ + 1] == '/')) {
          if (t_[p_] == '\n') ++line_;
          ++p_;
        }
        if (p_ + 1 >= t_.size()) throw IdlError(src_ + ":" + std::to_string(at) + ": unterminated comment");
        p_ += 2;
      } else if (c == '#' ) {  // preprocessor line (#include guards etc.): ignored
        while (p_ < t_.size() && t_[p_] != '\n') ++p_;
      } else {
        return;
      }
    }
  }
  const std::string& t_;
  const std::string& src_;
  std::size_t p_ = 0;
  int line_ = 1;
};

class Parser {
 public:
  static constexpr int kMaxDepth = 64;
  static constexpr std::uint64_t kMaxArray = 1u << 20;

  Parser(const std::string& text, const std::string& src, std::vector<IdlDecl>& decls)
      : text_(text), src_(src), toks_(Lexer(text, src).run()), decls_(decls) {}

  void run() {
    definitions(false);
    if (peek().kind != Tok::end) fail("unexpected '" + peek().text + "'");
  }

 private:
  const Tok& peek(std::size_t k = 0) const { return toks_[std::min(i_ + k, toks_.size() - 1)]; }
  const Tok& next() {
    const Tok& t = toks_[i_];
    if (i_ + 1 < toks_.size()) ++i_;
    return t;
  }
  bool is(const char* s, std::size_t k = 0) const { return peek(k).kind != Tok::end && peek(k).text == s; }
  [[noreturn]] void fail(const std::string& what) const {
    throw IdlError(src_ + ":" + std::to_string(peek().line) + ": " + what);
  }
  void expect(const char* s) {
    if (!is(s)) fail(std::string("expected '") + s + "', found '" + peek().text + "'");
    next();
  }
  std::string ident() {
    if (peek().kind != Tok::ident) fail("expected a name, found '" + peek().text + "'");
    return next().text;
  }
  std::string scope() const {
    std::string s;
    for (const auto& m : modules_) s += (s.empty() ? "" : "::") + m;
    return s;
  }
  std::string qualify(const std::string& n) const {
    const std::string s = scope();
    return s.empty() ? n : s + "::" + n;
  }
  void annotations() {
    while (is("@")) {
      next();
      ident();
      while (is("::")) {
        next();
        ident();
      }
      if (is("(")) {
        int depth = 0;
        do {
          if (is("(")) ++depth;
          if (is(")")) --depth;
          if (peek().kind == Tok::end) fail("unterminated annotation");
          next();
        } while (depth > 0);
      }
    }
  }

  void definitions(bool in_module) {
    for (;;) {
      annotations();
      if (peek().kind == Tok::end) return;
      if (in_module && is("}")) return;
      if (is(";")) {
        next();
        continue;
      }
      const std::string kw = peek().text;
      if (kw == "module") {
        const Depth guard(*this);
        next();
        modules_.push_back(ident());
        expect("{");
        definitions(true);
        expect("}");
        expect(";");
        modules_.pop_back();
      } else if (kw == "struct") {
        structure();
      } else if (kw == "typedef") {
        type_alias();
      } else if (kw == "const") {
        constant();
      } else if (kw == "enum") {
        enumeration();
      } else {
        fail("unsupported declaration '" + kw + "'");
      }
    }
  }

  // Resolves a (possibly scoped) name against the enclosing scopes.
  std::string lookup(const std::string& name, bool absolute) const {
    if (absolute) {
      if (find(name)) return name;
    } else {
      std::vector<std::string> scopes = modules_;
      for (;;) {
        std::string s;
        for (const auto& m : scopes) s += m + "::";
        if (find(s + name)) return s + name;
        if (scopes.empty()) break;
        scopes.pop_back();
      }
    }
    fail("unknown name '" + name + "'");
  }
  const IdlDecl* find(const std::string& fq) const {
    for (const auto& d : decls_) {
      if (d.name == fq) return &d;
    }
    return nullptr;
  }
  std::string scoped_name() {
    bool absolute = false;
    if (is("::")) {
      next();
      absolute = true;
    }
    std::string n = ident();
    while (is("::")) {
      next();
      n += "::" + ident();
    }
    return lookup(n, absolute);
  }

  // Nesting (modules, sequences, parentheses, unary signs) is bounded: the parser recurses.
  struct Depth {
    Parser& p;
    explicit Depth(Parser& parser) : p(parser) {
      if (p.depth_ >= kMaxDepth) {
        p.fail("nesting deeper than " + std::to_string(kMaxDepth) +
               " levels (modules, sequences, parentheses or signs)");
      }
      ++p.depth_;
    }
    ~Depth() { --p.depth_; }
    Depth(const Depth&) = delete;
    Depth& operator=(const Depth&) = delete;
  };

  // Constant expressions: integers, constant names, + - * / % << >> and parentheses, in
  // 64-bit signed arithmetic; a result that does not fit is an error, not a wrap.
  [[noreturn]] void overflow(const char* op, std::int64_t a, std::int64_t b) const {
    fail("constant expression overflows 64 bits: " + std::to_string(a) + " " + op + " " +
         std::to_string(b));
  }
  std::int64_t expr(std::set<std::string>& deps) { return additive(deps); }
  std::int64_t additive(std::set<std::string>& deps) {
    std::int64_t v = multiplicative(deps);
    while (is("+") || is("-")) {
      const bool plus = next().text == "+";
      const std::int64_t r = multiplicative(deps);
      std::int64_t out = 0;
      if (plus ? __builtin_add_overflow(v, r, &out) : __builtin_sub_overflow(v, r, &out)) {
        overflow(plus ? "+" : "-", v, r);
      }
      v = out;
    }
    return v;
  }
  std::int64_t multiplicative(std::set<std::string>& deps) {
    std::int64_t v = unary(deps);
    while (is("*") || is("/") || is("%") || is("<<") || is(">>")) {
      const std::string o = next().text;
      const std::int64_t r = unary(deps);
      if ((o == "/" || o == "%") && r == 0) fail("division by zero in a constant");
      if (o == "*") {
        std::int64_t out = 0;
        if (__builtin_mul_overflow(v, r, &out)) overflow("*", v, r);
        v = out;
      } else if (o == "/" || o == "%") {
        if (v == std::numeric_limits<std::int64_t>::min() && r == -1) overflow(o.c_str(), v, r);
        v = o == "/" ? v / r : v % r;
      } else {
        // Shifts: a count of 0..62, a non-negative left operand, and no bit shifted out.
        if (r < 0 || r > 62) fail("shift count " + std::to_string(r) + " out of range 0..62");
        if (v < 0) fail("shift of the negative value " + std::to_string(v));
        if (o == "<<") {
          if (v > (std::numeric_limits<std::int64_t>::max() >> r)) overflow("<<", v, r);
          v <<= r;
        } else {
          v >>= r;
        }
      }
    }
    return v;
  }
  std::int64_t unary(std::set<std::string>& deps) {
    const Depth guard(*this);
    if (is("-")) {
      next();
      const std::int64_t v = unary(deps);
      if (v == std::numeric_limits<std::int64_t>::min()) overflow("-", 0, v);
      return -v;
    }
    if (is("+")) {
      next();
      return unary(deps);
    }
    if (is("(")) {
      next();
      const std::int64_t v = expr(deps);
      expect(")");
      return v;
    }
    if (peek().kind == Tok::number) {
      const std::string t = next().text;
      std::int64_t v = 0;
      const bool hex = t.size() > 2 && t[0] == '0' && (t[1] == 'x' || t[1] == 'X');
      const char* b = t.data() + (hex ? 2 : 0);
      const auto r = std::from_chars(b, t.data() + t.size(), v, hex ? 16 : 10);
      if (r.ec == std::errc::result_out_of_range) fail("integer literal " + t + " does not fit 64 bits");
      if (r.ptr != t.data() + t.size()) {
        non_integral_ = true;  // a floating literal: kept as text only
        return 0;
      }
      return v;
    }
    if (peek().kind == Tok::literal || is("TRUE") || is("FALSE")) {
      non_integral_ = true;
      next();
      return 0;
    }
    const std::string n = scoped_name();
    const IdlDecl* d = find(n);
    if (d == nullptr || d->kind != IdlDecl::Kind::constant) fail("'" + n + "' is not a constant");
    deps.insert(n);
    return d->value;
  }
  std::uint32_t bound(std::set<std::string>& deps) {
    non_integral_ = false;
    const std::int64_t v = expr(deps);
    if (non_integral_ || v <= 0 || v > 0x7FFFFFFF) fail("bound must be a positive integer");
    return static_cast<std::uint32_t>(v);
  }

  IdlTypeRef type_spec(std::set<std::string>& deps) {
    const Depth guard(*this);
    IdlTypeRef t;
    const std::string w = peek().text;
    auto prim = [&](Primitive p) {
      t.kind = IdlTypeRef::Kind::primitive;
      t.primitive = p;
    };
    if (w == "sequence") {
      next();
      expect("<");
      t.kind = IdlTypeRef::Kind::sequence;
      t.element = std::make_shared<IdlTypeRef>(type_spec(deps));
      if (is(",")) {
        next();
        t.bound = bound(deps);
      }
      expect(">");
      return t;
    }
    if (w == "string" || w == "wstring") {
      next();
      prim(Primitive::string);
      if (is("<")) {
        next();
        t.bound = bound(deps);
        expect(">");
      }
      return t;
    }
    if (w == "unsigned") {
      next();
      if (is("short")) {
        next();
        prim(Primitive::uint16);
      } else if (is("long")) {
        next();
        if (is("long")) {
          next();
          prim(Primitive::uint64);
        } else {
          prim(Primitive::uint32);
        }
      } else {
        fail("expected 'short' or 'long' after 'unsigned'");
      }
      return t;
    }
    if (w == "long") {
      next();
      if (is("long")) {
        next();
        prim(Primitive::int64);
      } else if (is("double")) {
        fail("long double is not supported");
      } else {
        prim(Primitive::int32);
      }
      return t;
    }
    static const std::map<std::string, Primitive> simple = {
        {"boolean", Primitive::boolean}, {"octet", Primitive::octet},   {"char", Primitive::char8},
        {"wchar", Primitive::uint16},    {"short", Primitive::int16},   {"float", Primitive::float32},
        {"double", Primitive::float64},  {"int8", Primitive::int8},     {"uint8", Primitive::uint8},
        {"int16", Primitive::int16},     {"uint16", Primitive::uint16}, {"int32", Primitive::int32},
        {"uint32", Primitive::uint32},   {"int64", Primitive::int64},   {"uint64", Primitive::uint64}};
    if (auto it = simple.find(w); it != simple.end() && peek().kind == Tok::ident) {
      next();
      prim(it->second);
      return t;
    }
    t.kind = IdlTypeRef::Kind::named;
    t.name = scoped_name();
    const IdlDecl* d = find(t.name);
    if (d->kind == IdlDecl::Kind::constant) fail("'" + t.name + "' is a constant, not a type");
    deps.insert(t.name);
    return t;
  }

  // Fixed array dimensions; their product (elements of the array) is at most kMaxArray.
  std::vector<std::uint32_t> dims(std::set<std::string>& deps) {
    std::vector<std::uint32_t> d;
    std::uint64_t elements = 1;
    while (is("[")) {
      next();
      d.push_back(bound(deps));
      elements *= d.back();
      if (elements > kMaxArray) {
        fail("array of " + std::to_string(elements) + " elements; at most " +
             std::to_string(kMaxArray));
      }
      expect("]");
    }
    return d;
  }

  IdlDecl begin(IdlDecl::Kind k, std::size_t start) {
    IdlDecl d;
    d.kind = k;
    d.scope = scope();
    start_ = start;
    return d;
  }
  void finish(IdlDecl& d) {
    const Tok& semi = toks_[i_ - 1];
    d.text = text_.substr(start_, semi.finish - start_);
    if (find(d.name)) fail("'" + d.name + "' is declared twice");
    decls_.push_back(std::move(d));
  }

  void structure() {
    const std::size_t start = next().begin;  // "struct"
    IdlDecl d = begin(IdlDecl::Kind::structure, start);
    d.name = qualify(ident());
    if (is(";")) {  // forward declaration
      next();
      return;
    }
    if (is(":")) fail("struct inheritance is not supported");
    expect("{");
    while (!is("}")) {
      annotations();
      if (is("}")) break;
      IdlTypeRef t = type_spec(d.deps);
      for (;;) {
        annotations();
        IdlMember m;
        m.name = ident();
        m.type = t;
        m.dims = dims(d.deps);
        annotations();
        d.members.push_back(std::move(m));
        if (is(",")) {
          next();
          continue;
        }
        break;
      }
      expect(";");
    }
    expect("}");
    expect(";");
    finish(d);
  }

  void type_alias() {
    const std::size_t start = next().begin;  // "typedef"
    IdlDecl d = begin(IdlDecl::Kind::type_alias, start);
    d.type = type_spec(d.deps);
    d.name = qualify(ident());
    d.dims = dims(d.deps);
    if (is(",")) fail("one name per typedef, please");
    expect(";");
    finish(d);
  }

  void constant() {
    const std::size_t start = next().begin;  // "const"
    IdlDecl d = begin(IdlDecl::Kind::constant, start);
    d.type = type_spec(d.deps);
    d.name = qualify(ident());
    expect("=");
    non_integral_ = false;
    d.value = expr(d.deps);
    expect(";");
    finish(d);
  }

  void enumeration() {
    const std::size_t start = next().begin;  // "enum"
    IdlDecl d = begin(IdlDecl::Kind::enumeration, start);
    d.name = qualify(ident());
    expect("{");
    while (!is("}")) {
      annotations();
      d.enumerators.push_back(ident());
      annotations();
      if (is(",")) next();
    }
    expect("}");
    expect(";");
    finish(d);
  }

  const std::string& text_;
  const std::string& src_;
  std::vector<Tok> toks_;
  std::vector<IdlDecl>& decls_;
  std::size_t i_ = 0;
  std::size_t start_ = 0;
  std::vector<std::string> modules_;
  bool non_integral_ = false;
  int depth_ = 0;
};

std::vector<std::string> split_scope(const std::string& s) {
  std::vector<std::string> out;
  std::size_t b = 0;
  while (!s.empty()) {
    const std::size_t e = s.find("::", b);
    out.push_back(s.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 2;
  }
  return out;
}

}  // namespace

IdlModel IdlModel::parse(const std::string& text, const std::string& source) {
  IdlModel m;
  Parser(text, source, m.decls_).run();
  return m;
}

const IdlDecl* IdlModel::find(const std::string& fq) const noexcept {
  for (const auto& d : decls_) {
    if (d.name == fq) return &d;
  }
  return nullptr;
}

IdlTypeRef IdlModel::resolve(const IdlTypeRef& t, std::vector<std::uint32_t>& dims) const {
  IdlTypeRef cur = t;
  for (int guard = 0; guard < 64 && cur.kind == IdlTypeRef::Kind::named; ++guard) {
    const IdlDecl* d = find(cur.name);
    if (d == nullptr || d->kind != IdlDecl::Kind::type_alias) return cur;
    dims.insert(dims.end(), d->dims.begin(), d->dims.end());
    cur = d->type;
  }
  return cur;
}

std::vector<std::string> IdlModel::struct_names() const {
  std::vector<std::string> out;
  for (const auto& d : decls_) {
    if (d.kind == IdlDecl::Kind::structure) out.push_back(d.name);
  }
  return out;
}

std::string IdlModel::flattened(const std::string& fq_name) const {
  const IdlDecl* root = find(fq_name);
  if (root == nullptr) throw IdlError("IDL: unknown type '" + fq_name + "'");
  std::set<std::string> need;
  // Iterative: a chain of thousands of typedefs must not exhaust the stack.
  auto add = [&](const IdlDecl& first) {
    std::vector<const IdlDecl*> todo{&first};
    while (!todo.empty()) {
      const IdlDecl* d = todo.back();
      todo.pop_back();
      if (!need.insert(d->name).second) continue;
      for (const auto& n : d->deps) {
        if (const IdlDecl* x = find(n)) todo.push_back(x);
      }
    }
  };
  add(*root);
  for (const auto& d : decls_) {
    if (d.kind == IdlDecl::Kind::constant && d.scope == root->scope) add(d);
  }
  std::string out;
  std::vector<std::string> open;
  for (const auto& d : decls_) {
    if (!need.count(d.name)) continue;
    const std::vector<std::string> want = split_scope(d.scope);
    std::size_t common = 0;
    while (common < open.size() && common < want.size() && open[common] == want[common]) ++common;
    while (open.size() > common) {
      open.pop_back();
      out += std::string(open.size() * 2, ' ') + "};\n";
    }
    while (open.size() < want.size()) {
      out += std::string(open.size() * 2, ' ') + "module " + want[open.size()] + " {\n";
      open.push_back(want[open.size()]);
    }
    out += std::string(open.size() * 2, ' ') + d.text + "\n";
  }
  while (!open.empty()) {
    open.pop_back();
    out += std::string(open.size() * 2, ' ') + "};\n";
  }
  return out;
}

}  // namespace dtr::tools
