#ifndef OMNI_MSG_FIXED_STRING_HPP
#define OMNI_MSG_FIXED_STRING_HPP

#include <algorithm>
#include <array>
#include <cstddef>
#include <string_view>

namespace omni::msg {

// The plain-struct mapping of IDL's string<N>: fixed capacity, so a sample
// never touches the heap, and always NUL-padded, so defaulted == compares the
// text and nothing else.
template <std::size_t N>
class FixedString {
 public:
  constexpr FixedString() = default;
  constexpr FixedString(std::string_view text) { assign(text); }  // NOLINT: implicit on purpose

  // Returns false when the text did not fit and was cut to N characters.
  constexpr bool assign(std::string_view text) {
    const std::size_t n = std::min(text.size(), N);
    data_.fill('\0');
    std::copy_n(text.begin(), n, data_.begin());
    return n == text.size();
  }

  constexpr std::string_view view() const { return std::string_view(data_.data(), size()); }
  constexpr const char* c_str() const { return data_.data(); }
  constexpr std::size_t size() const {
    return static_cast<std::size_t>(std::find(data_.begin(), data_.end(), '\0') - data_.begin());
  }
  constexpr bool empty() const { return data_[0] == '\0'; }
  static constexpr std::size_t capacity() { return N; }

  constexpr bool operator==(const FixedString&) const = default;
  constexpr bool operator==(std::string_view text) const { return view() == text; }

 private:
  std::array<char, N + 1> data_{};
};

}  // namespace omni::msg

#endif  // OMNI_MSG_FIXED_STRING_HPP
