#pragma once
// The OMG IDL subset our types use (idl/dtr.idl), parsed into declarations: modules,
// structs, typedefs, enums, constants; primitive types, string<N>, sequence<T, N>, fixed
// arrays, annotations (skipped). Used to decode CDR generically (CdrDecoder) and to write
// the flattened IDL of each type into MCAP schemas (schema encoding "omgidl").
#include <cstdint>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace dtr::tools {

class IdlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Primitive {
  boolean, octet, char8, int8, uint8, int16, uint16, int32, uint32, int64, uint64,
  float32, float64, string
};
const char* primitive_name(Primitive p) noexcept;  // IDL spelling ("unsigned long", ...)

struct IdlTypeRef {
  enum class Kind { primitive, sequence, named };
  Kind kind = Kind::primitive;
  Primitive primitive = Primitive::int32;
  std::uint32_t bound = 0;                // string<N>, sequence<T, N>; 0 = unbounded
  std::shared_ptr<IdlTypeRef> element;    // sequence element type
  std::string name;                       // named: fully qualified ("dtr::msg::SampleHeader")
};

struct IdlMember {
  std::string name;
  IdlTypeRef type;
  std::vector<std::uint32_t> dims;        // fixed array dimensions, outermost first
};

struct IdlDecl {
  enum class Kind { constant, structure, type_alias, enumeration };
  Kind kind = Kind::structure;
  std::string name;                       // fully qualified
  std::string scope;                      // enclosing modules ("dtr::msg")
  std::string text;                       // source text, keyword to ';' (comments kept)
  std::vector<IdlMember> members;         // structure
  IdlTypeRef type;                        // type_alias target, constant type
  std::vector<std::uint32_t> dims;        // type_alias array dimensions
  std::vector<std::string> enumerators;   // enumeration
  std::int64_t value = 0;                 // integral constant value
  std::set<std::string> deps;             // fully qualified names this declaration uses
};

class IdlModel {
 public:
  // Throws IdlError "SOURCE:LINE: what".
  static IdlModel parse(const std::string& text, const std::string& source);

  const std::vector<IdlDecl>& decls() const noexcept { return decls_; }
  const IdlDecl* find(const std::string& fq_name) const noexcept;
  // Follows typedefs to the underlying type (dims of the aliases are appended to `dims`).
  IdlTypeRef resolve(const IdlTypeRef& t, std::vector<std::uint32_t>& dims) const;
  // Fully qualified names of every struct.
  std::vector<std::string> struct_names() const;
  // The flattened IDL of one type: its declaration and everything it depends on, plus the
  // constants of its module (the named values of octet fields), inside its modules, in
  // declaration order. Throws IdlError for an unknown name.
  std::string flattened(const std::string& fq_name) const;

 private:
  std::vector<IdlDecl> decls_;
};

}  // namespace dtr::tools
