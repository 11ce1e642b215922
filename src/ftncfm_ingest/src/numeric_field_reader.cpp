#include "ftncfm_ingest/numeric_field_reader.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace ftncfm::ingest {
namespace {

using Pick = NumericFieldReader::Pick;

bool isNumber(FieldKind kind) { return kind != FieldKind::kString && kind != FieldKind::kMessage; }

bool hasNumbers(const MessageDefinition& d, size_t type) {
  for (const MessageField& f : d.type(type).fields) {
    if (isNumber(f.kind) || (f.kind == FieldKind::kMessage && hasNumbers(d, f.message))) {
      return true;
    }
  }
  return false;
}

// "name" or "name[12]".
std::pair<std::string, std::optional<uint32_t>> splitStep(const std::string& step,
                                                          const std::string& path) {
  const auto bracket = step.find('[');
  if (bracket == std::string::npos) return {step, std::nullopt};
  const std::string digits = step.substr(bracket + 1, step.size() - bracket - 2);
  if (step.back() != ']' || digits.empty() || digits.size() > 9 ||
      digits.find_first_not_of("0123456789") != std::string::npos) {
    throw std::invalid_argument("field path '" + path + "': bad index in '" + step + "'");
  }
  return {step.substr(0, bracket), static_cast<uint32_t>(std::stoul(digits))};
}

void compilePath(const MessageDefinition& d, const std::string& path, size_t path_index,
                 std::vector<Pick>& picks) {
  const auto bad = [&](const std::string& problem) {
    throw std::invalid_argument("field path '" + path + "' in " + d.datatype() + ": " + problem);
  };
  if (path.empty()) bad("empty path");
  size_t type = 0;
  std::vector<Pick>* level = &picks;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    const bool last = dot == std::string::npos;
    const std::string step = path.substr(start, last ? std::string::npos : dot - start);
    const auto split = splitStep(step, path);
    const std::string& name = split.first;
    const std::optional<uint32_t>& index = split.second;
    const auto& fields = d.type(type).fields;
    const auto field = std::find_if(fields.begin(), fields.end(),
                                    [&](const MessageField& f) { return f.name == name; });
    if (field == fields.end()) {
      std::string names;
      for (const auto& f : fields) names += (names.empty() ? "" : ", ") + f.name;
      bad(d.type(type).name + " has no field '" + name + "' (it has: " + names + ")");
    }
    if (index && field->array == MessageField::Array::kNone) bad("'" + name + "' is not an array");
    if (index && field->array == MessageField::Array::kFixed && *index >= field->fixed_length) {
      bad("'" + name + "' has " + std::to_string(field->fixed_length) + " entries");
    }
    const size_t field_index = static_cast<size_t>(field - fields.begin());
    auto pick = std::find_if(level->begin(), level->end(), [&](const Pick& p) {
      return p.field == field_index && p.index == index;
    });
    if (pick == level->end()) {
      level->push_back({field_index, index, name, {}, {}});
      pick = level->end() - 1;
    }
    if (last) {
      if (field->kind == FieldKind::kString) bad("'" + name + "' is a string, not a number");
      if (field->kind == FieldKind::kMessage && !hasNumbers(d, field->message)) {
        bad("'" + name + "' holds no numbers");
      }
      pick->whole_paths.push_back(path_index);
      return;
    }
    if (field->kind != FieldKind::kMessage) bad("'" + name + "' is not a message");
    type = field->message;
    level = &pick->sub;
    start = dot + 1;
  }
}

// The cursor over one message's bytes; every read and skip checks the bytes that remain.
class Cursor {
 public:
  Cursor(const MessageDefinition& d, const uint8_t* data, size_t size)
      : d_(d), data_(data), size_(size) {}

  size_t remaining() const { return size_ - at_; }
  size_t at() const { return at_; }
  void seek(size_t at) { at_ = at; }

  [[noreturn]] void fail(const std::string& problem) const {
    throw std::invalid_argument("corrupt " + d_.datatype() + " message (" +
                                std::to_string(size_) + " bytes): " + problem);
  }

  // Field names are joined only for an error: the walk itself builds no strings.
  static std::string join(const std::string& prefix, const std::string& name) {
    return prefix.empty() ? name : name.empty() ? prefix : prefix + "." + name;
  }

  void skip(size_t bytes, const std::string& prefix, const std::string& name = "") {
    if (bytes > remaining()) {
      fail(join(prefix, name) + " needs " + std::to_string(bytes) + " bytes at offset " + std::to_string(at_) +
           ", only " + std::to_string(remaining()) + " remain");
    }
    at_ += bytes;
  }

  template <typename T>
  T get(const std::string& prefix, const std::string& name = "") {
    T value;
    const size_t at = at_;
    skip(sizeof(T), prefix, name);
    std::memcpy(&value, data_ + at, sizeof(T));  // ROS serialization is little-endian, as is x86-64
    return value;
  }

  // Entries of an array field (1 for a plain field), checked against the fewest bytes they take.
  size_t count(const MessageField& f, size_t element_min, const std::string& prefix) {
    size_t n = 1;
    if (f.array == MessageField::Array::kVariable) n = get<uint32_t>(prefix, f.name);
    if (f.array == MessageField::Array::kFixed) n = f.fixed_length;
    if (element_min > 0 && n > remaining() / element_min) {
      fail(join(prefix, f.name) + " of " + std::to_string(n) + " entries needs at least " +
           std::to_string(n) + " x " + std::to_string(element_min) + " bytes, only " +
           std::to_string(remaining()) + " remain");
    }
    return n;
  }

  double number(FieldKind kind, const std::string& what) {
    switch (kind) {
      case FieldKind::kBool:
      case FieldKind::kUint8:
        return get<uint8_t>(what);
      case FieldKind::kInt8:
        return get<int8_t>(what);
      case FieldKind::kInt16:
        return get<int16_t>(what);
      case FieldKind::kUint16:
        return get<uint16_t>(what);
      case FieldKind::kInt32:
        return get<int32_t>(what);
      case FieldKind::kUint32:
        return get<uint32_t>(what);
      case FieldKind::kInt64:
        return static_cast<double>(get<int64_t>(what));
      case FieldKind::kUint64:
        return static_cast<double>(get<uint64_t>(what));
      case FieldKind::kFloat32:
        return get<float>(what);
      case FieldKind::kFloat64:
        return get<double>(what);
      case FieldKind::kTime: {
        const double sec = get<uint32_t>(what);
        return sec + 1e-9 * get<uint32_t>(what);
      }
      case FieldKind::kDuration: {
        const double sec = get<int32_t>(what);
        return sec + 1e-9 * get<int32_t>(what);
      }
      case FieldKind::kString:
      case FieldKind::kMessage:
        break;
    }
    fail("internal: " + what + " is not a number");
  }

  static size_t elementMin(const MessageDefinition& d, const MessageField& f) {
    if (f.kind == FieldKind::kString) return 4;
    if (f.kind == FieldKind::kMessage) return d.type(f.message).min_size;
    return primitiveSize(f.kind);
  }

  void skipField(const MessageField& f, const std::string& prefix) {
    const size_t n = count(f, elementMin(d_, f), prefix);
    if (f.kind == FieldKind::kString) {
      for (size_t i = 0; i < n; ++i) skip(get<uint32_t>(prefix, f.name), prefix, f.name);
    } else if (f.kind != FieldKind::kMessage) {
      skip(n * primitiveSize(f.kind), prefix, f.name);  // n * size <= remaining: count() checked
    } else if (d_.type(f.message).fixed) {
      skip(n * d_.type(f.message).size, prefix, f.name);
    } else {
      const std::string inner = join(prefix, f.name);
      for (size_t i = 0; i < n; ++i) skipType(f.message, inner);
    }
  }

  void skipType(size_t type, const std::string& prefix) {
    for (const MessageField& f : d_.type(type).fields) skipField(f, prefix);
  }

 private:
  const MessageDefinition& d_;
  const uint8_t* data_;
  size_t size_;
  size_t at_ = 0;
};

struct Tagged {
  size_t path;
  NamedValue value;
};

class Walk {
 public:
  Walk(const MessageDefinition& d, Cursor& c, std::vector<Tagged>& out) : d_(d), c_(c), out_(out) {}

  // Every number of a type, for path `path`, names below `prefix`.
  void all(size_t type, size_t path, const std::string& prefix) {
    for (const MessageField& f : d_.type(type).fields) {
      if (f.kind == FieldKind::kString) {
        c_.skipField(f, prefix);
        continue;
      }
      eachEntry(f, {}, prefix, [&](const std::string& name, size_t) {
        if (f.kind == FieldKind::kMessage) {
          all(f.message, path, name);
        } else {
          out_.push_back({path, {name, c_.number(f.kind, name)}});
        }
      });
    }
  }

  void picked(size_t type, const std::vector<Pick>& picks, const std::string& prefix) {
    const auto& fields = d_.type(type).fields;
    for (size_t i = 0; i < fields.size(); ++i) {
      const MessageField& f = fields[i];
      std::vector<const Pick*> here;
      for (const Pick& p : picks) {
        if (p.field == i) here.push_back(&p);
      }
      if (here.empty()) {
        c_.skipField(f, prefix);
        continue;
      }
      eachEntry(f, here, prefix, [&](const std::string& name, size_t entry) {
        const size_t start = c_.at();
        size_t end = start;
        bool consumed = false;
        for (const Pick* p : here) {
          if (p->index && *p->index != entry) continue;
          for (size_t path : p->whole_paths) {
            c_.seek(start);
            if (f.kind == FieldKind::kMessage) {
              all(f.message, path, name);
            } else {
              out_.push_back({path, {name, c_.number(f.kind, name)}});
            }
            end = c_.at();
            consumed = true;
          }
          if (!p->sub.empty()) {
            c_.seek(start);
            picked(f.message, p->sub, name);
            end = c_.at();
            consumed = true;
          }
        }
        if (!consumed) {  // an entry no [i] asks for
          MessageField one = f;  // this entry alone, named as a whole
          one.array = MessageField::Array::kNone;
          one.name.clear();
          c_.skipField(one, name);
          end = c_.at();
        }
        c_.seek(end);
      });
    }
  }

 private:
  // Calls visit(name, i) for each entry i of f (once for a plain field), with the count checked
  // first and every [i] of the picks `here` within it.
  template <typename Visit>
  void eachEntry(const MessageField& f, const std::vector<const Pick*>& here,
                 const std::string& prefix, Visit visit) {
    const size_t n = c_.count(f, Cursor::elementMin(d_, f), prefix);
    const std::string base = Cursor::join(prefix, f.name);
    if (f.kind == FieldKind::kMessage && d_.type(f.message).fixed &&
        d_.type(f.message).size == 0) {
      return;  // entries of no bytes hold no numbers: nothing to visit, however many
    }
    for (const Pick* p : here) {
      if (p->index && *p->index >= n) {
        c_.fail(base + " has " + std::to_string(n) + " entries, the path asks for [" +
                std::to_string(*p->index) + "]");
      }
    }
    for (size_t i = 0; i < n; ++i) {
      visit(f.array == MessageField::Array::kNone ? base : base + "[" + std::to_string(i) + "]",
            i);
    }
  }

  const MessageDefinition& d_;
  Cursor& c_;
  std::vector<Tagged>& out_;
};

}  // namespace

NumericFieldReader::NumericFieldReader(MessageDefinition definition,
                                       const std::vector<std::string>& paths)
    : definition_(std::move(definition)), paths_(paths) {
  if (paths.empty()) {
    throw std::invalid_argument("no field paths given for " + definition_.datatype());
  }
  for (size_t i = 0; i < paths.size(); ++i) compilePath(definition_, paths[i], i, root_);
  const auto& fields = definition_.root().fields;
  has_header_ = !fields.empty() && fields[0].kind == FieldKind::kMessage &&
                fields[0].array == MessageField::Array::kNone &&
                definition_.type(fields[0].message).name == "std_msgs/Header";
}

PickedValues NumericFieldReader::read(const uint8_t* data, size_t size) const {
  Cursor cursor(definition_, data, size);
  PickedValues result;
  if (has_header_) {
    cursor.skip(4, "header seq");
    const uint32_t sec = cursor.get<uint32_t>("header stamp");
    const uint32_t nsec = cursor.get<uint32_t>("header stamp");
    if (sec != 0 || nsec != 0) result.stamp_ns = int64_t{sec} * 1000000000 + nsec;
    cursor.seek(0);
  }
  std::vector<Tagged> tagged;
  Walk(definition_, cursor, tagged).picked(0, root_, "");
  // Fields the paths do not name were skipped, so the cursor stands at the message's end.
  if (cursor.remaining() != 0) {
    cursor.fail(std::to_string(cursor.remaining()) + " bytes left after the last field");
  }
  std::stable_sort(tagged.begin(), tagged.end(),
                   [](const Tagged& a, const Tagged& b) { return a.path < b.path; });
  result.values.reserve(tagged.size());
  for (auto& t : tagged) result.values.push_back(std::move(t.value));
  return result;
}

}  // namespace ftncfm::ingest
