// A value or an error, for results that ordinary bad input can fail (a parse, a scene match, a
// counterexample): callers branch on ok() instead of catching exceptions.
#pragma once

#include <utility>
#include <variant>

namespace ftncfm {
namespace contrast {

template <typename T, typename E>
class Expected {
 public:
  Expected(T value)
      : v_(std::in_place_index<0>, std::move(value)) {}  // NOLINT: implicit on purpose
  Expected(E error)
      : v_(std::in_place_index<1>, std::move(error)) {}  // NOLINT: implicit on purpose

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  // Throw std::bad_variant_access when asked for the side that is not there.
  const T& value() const { return std::get<0>(v_); }
  T& value() { return std::get<0>(v_); }
  const E& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, E> v_;
};

}  // namespace contrast
}  // namespace ftncfm
