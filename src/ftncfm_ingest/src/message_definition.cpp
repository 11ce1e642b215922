#include "ftncfm_ingest/message_definition.h"

#include <cctype>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

namespace ftncfm::ingest {
namespace {

constexpr size_t kMaxNesting = 32;
constexpr size_t kMax = std::numeric_limits<size_t>::max();
size_t addSat(size_t a, size_t b) { return a > kMax - b ? kMax : a + b; }
size_t mulSat(size_t a, size_t b) { return b != 0 && a > kMax / b ? kMax : a * b; }

std::optional<FieldKind> builtin(const std::string& type) {
  static const std::map<std::string, FieldKind> kinds = {
      {"bool", FieldKind::kBool},        {"int8", FieldKind::kInt8},
      {"byte", FieldKind::kInt8},        {"uint8", FieldKind::kUint8},
      {"char", FieldKind::kUint8},       {"int16", FieldKind::kInt16},
      {"uint16", FieldKind::kUint16},    {"int32", FieldKind::kInt32},
      {"uint32", FieldKind::kUint32},    {"int64", FieldKind::kInt64},
      {"uint64", FieldKind::kUint64},    {"float32", FieldKind::kFloat32},
      {"float64", FieldKind::kFloat64},  {"string", FieldKind::kString},
      {"time", FieldKind::kTime},        {"duration", FieldKind::kDuration}};
  const auto it = kinds.find(type);
  if (it == kinds.end()) return std::nullopt;
  return it->second;
}

bool isIdentifier(const std::string& s, bool allow_slash) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && !(allow_slash && c == '/')) {
      return false;
    }
  }
  return true;
}

// One line "type name" of a section, before its type is resolved.
struct RawField {
  std::string type;  // without the array suffix
  std::string name;
  MessageField::Array array = MessageField::Array::kNone;
  uint32_t fixed_length = 0;
  size_t line = 0;
};

struct Section {
  std::string name;
  std::vector<RawField> fields;
};

class Parser {
 public:
  Parser(const std::string& datatype, const std::string& text) : datatype_(datatype) {
    if (!isIdentifier(datatype, true) || datatype.find('/') == std::string::npos) {
      fail(0, "datatype '" + datatype + "' is not pkg/Type");
    }
    split(text);
  }

  std::vector<MessageType> resolve() {
    resolveType(datatype_, 0, 0);
    for (size_t i = 0; i < types_.size(); ++i) computeSize(i);
    return std::move(types_);
  }

 private:
  [[noreturn]] void fail(size_t line, const std::string& problem) const {
    throw std::invalid_argument("message definition of " + datatype_ +
                                (line ? ", line " + std::to_string(line) : std::string()) + ": " +
                                problem);
  }

  void split(const std::string& text) {
    std::istringstream in(text);
    std::string line;
    size_t number = 0;
    Section* current = &sections_[datatype_];
    current->name = datatype_;
    bool expect_header = false;
    while (std::getline(in, line)) {
      ++number;
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      std::istringstream words(line);
      std::string first, second, extra;
      words >> first;
      if (first.empty()) continue;
      if (first.rfind("===", 0) == 0) {
        expect_header = true;
        continue;
      }
      words >> second >> extra;
      if (expect_header) {
        if (first != "MSG:" || !isIdentifier(second, true) || !extra.empty()) {
          fail(number, "expected 'MSG: pkg/Type' after a separator line");
        }
        if (sections_.count(second)) fail(number, "type " + second + " is defined twice");
        current = &sections_[second];
        current->name = second;
        expect_header = false;
        continue;
      }
      if (line.find('=') != std::string::npos) {  // a constant: not part of the serialization
        if (!builtin(first)) fail(number, "constant of non-builtin type '" + first + "'");
        continue;
      }
      if (second.empty() || !extra.empty()) fail(number, "expected 'type name', got '" + line + "'");
      current->fields.push_back(field(first, second, number));
    }
    if (expect_header) fail(number, "the text ends after a separator line");
  }

  RawField field(const std::string& type, const std::string& name, size_t line) const {
    RawField f;
    f.name = name;
    f.line = line;
    if (!isIdentifier(name, false)) fail(line, "field name '" + name + "' is not an identifier");
    const auto bracket = type.find('[');
    f.type = type.substr(0, bracket);
    if (bracket != std::string::npos) {
      const std::string size = type.substr(bracket + 1);
      if (size.empty() || size.back() != ']') fail(line, "bad array type '" + type + "'");
      const std::string digits = size.substr(0, size.size() - 1);
      if (digits.empty()) {
        f.array = MessageField::Array::kVariable;
      } else {
        if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) {
          fail(line, "bad array length in '" + type + "'");
        }
        f.array = MessageField::Array::kFixed;
        f.fixed_length = static_cast<uint32_t>(std::stoul(digits));
      }
    }
    if (!isIdentifier(f.type, true)) fail(line, "field type '" + type + "' is not a type name");
    return f;
  }

  // Full name of a nested type used inside package `package`.
  static std::string qualified(const std::string& type, const std::string& package) {
    if (type == "Header") return "std_msgs/Header";
    if (type.find('/') != std::string::npos) return type;
    return package + "/" + type;
  }

  size_t resolveType(const std::string& name, size_t used_at, size_t depth) {
    // Real messages nest a few levels; a bound keeps a hostile definition off the stack's end.
    if (depth > kMaxNesting) fail(used_at, "types nest deeper than " + std::to_string(kMaxNesting));
    const auto known = index_.find(name);
    if (known != index_.end()) {
      if (in_progress_.count(name)) fail(used_at, "type " + name + " contains itself");
      return known->second;
    }
    const auto section = sections_.find(name);
    if (section == sections_.end()) {
      fail(used_at, "nested type " + name + " has no 'MSG: " + name + "' section");
    }
    const size_t index = types_.size();
    index_[name] = index;
    in_progress_.insert(name);
    types_.emplace_back();
    types_[index].name = name;
    const std::string package = name.substr(0, name.find('/'));
    std::vector<MessageField> fields;
    for (const RawField& raw : section->second.fields) {
      MessageField f;
      f.name = raw.name;
      f.array = raw.array;
      f.fixed_length = raw.fixed_length;
      if (const auto kind = builtin(raw.type)) {
        f.kind = *kind;
      } else {
        f.kind = FieldKind::kMessage;
        f.message = resolveType(qualified(raw.type, package), raw.line, depth + 1);
      }
      fields.push_back(f);
    }
    types_[index].fields = std::move(fields);  // types_ may have grown: index, not a reference
    in_progress_.erase(name);
    return index;
  }

  void computeSize(size_t index) {
    if (sized_.count(index)) return;
    MessageType& type = types_[index];
    bool fixed = true;
    size_t size = 0, min_size = 0;
    for (const MessageField& f : type.fields) {
      bool element_fixed = true;
      size_t element = primitiveSize(f.kind), element_min = element;
      if (f.kind == FieldKind::kString) {
        element_fixed = false;
        element_min = 4;
      } else if (f.kind == FieldKind::kMessage) {
        computeSize(f.message);
        const MessageType& nested = types_[f.message];
        element_fixed = nested.fixed;
        element = nested.size;
        element_min = nested.min_size;
      }
      switch (f.array) {
        case MessageField::Array::kNone:
          fixed = fixed && element_fixed;
          size = addSat(size, element);
          min_size = addSat(min_size, element_min);
          break;
        case MessageField::Array::kVariable:
          fixed = false;
          min_size = addSat(min_size, 4);
          break;
        case MessageField::Array::kFixed:
          fixed = fixed && element_fixed;
          size = addSat(size, mulSat(element, f.fixed_length));
          min_size = addSat(min_size, mulSat(element_min, f.fixed_length));
          break;
      }
    }
    types_[index].fixed = fixed;
    types_[index].size = fixed ? size : 0;
    types_[index].min_size = min_size;
    sized_.insert(index);
  }

  std::string datatype_;
  std::map<std::string, Section> sections_;
  std::vector<MessageType> types_;
  std::map<std::string, size_t> index_;
  std::set<std::string> in_progress_;
  std::set<size_t> sized_;
};

}  // namespace

size_t primitiveSize(FieldKind kind) {
  switch (kind) {
    case FieldKind::kBool:
    case FieldKind::kInt8:
    case FieldKind::kUint8:
      return 1;
    case FieldKind::kInt16:
    case FieldKind::kUint16:
      return 2;
    case FieldKind::kInt32:
    case FieldKind::kUint32:
    case FieldKind::kFloat32:
      return 4;
    case FieldKind::kInt64:
    case FieldKind::kUint64:
    case FieldKind::kFloat64:
    case FieldKind::kTime:
    case FieldKind::kDuration:
      return 8;
    case FieldKind::kString:
    case FieldKind::kMessage:
      return 0;
  }
  return 0;
}

MessageDefinition::MessageDefinition(const std::string& datatype, const std::string& text)
    : types_(Parser(datatype, text).resolve()) {}

}  // namespace ftncfm::ingest
