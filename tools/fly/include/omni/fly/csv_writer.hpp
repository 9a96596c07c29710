#ifndef OMNI_FLY_CSV_WRITER_HPP
#define OMNI_FLY_CSV_WRITER_HPP

#include <fmt/format.h>

#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "omni/msg/fields.hpp"
#include "omni/msg/fixed_string.hpp"

namespace omni::fly {

// One recorded file, whatever its topic: the session flushes them all alike.
class CsvFile {
 public:
  explicit CsvFile(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "w")) {
    if (!file_) throw std::runtime_error("cannot write " + path);
    std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  }
  virtual ~CsvFile() {
    if (file_) std::fclose(file_);
  }
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;

  bool flush() { return ok_ = ok_ && std::fflush(file_) == 0; }
  bool ok() const { return ok_; }
  std::uint64_t rows() const { return rows_; }
  const std::string& path() const { return path_; }

 protected:
  void put(const std::string& text, bool row) {
    ok_ = ok_ && std::fwrite(text.data(), 1, text.size(), file_) == text.size();
    if (row) ++rows_;
  }

 private:
  std::string path_;
  std::FILE* file_;
  bool ok_ = true;
  std::uint64_t rows_ = 0;
};

// One topic into one CSV file: a header row from the IDL field names, then one row per sample
// with every leaf field. Doubles are written in their shortest exact form, so a recording reads
// back bit for bit. Buffered; the destructor flushes, and a write error is kept for the report
// rather than thrown from a DDS callback.
template <class T>
class CsvWriter : public CsvFile {
 public:
  explicit CsvWriter(const std::string& path) : CsvFile(path) {
    std::string header;
    msg::visit_fields(T{}, "",
                      [&](std::string_view prefix, std::string_view name, int index, const auto&) {
                        if (!header.empty()) header += ',';
                        header += prefix;
                        header += name;
                        if (index >= 0) header += fmt::format("[{}]", index);
                      });
    header += '\n';
    put(header, false);
  }

  void write(const T& sample) {
    row_.clear();
    bool first = true;
    msg::visit_fields(sample, "", [&](std::string_view, std::string_view, int, const auto& v) {
      if (!first) row_ += ',';
      first = false;
      append(v);
    });
    row_ += '\n';
    put(row_, true);
  }

 private:
  template <class V>
  void append(const V& v) {
    if constexpr (std::is_same_v<V, bool>) {
      row_ += v ? '1' : '0';
    } else if constexpr (std::is_arithmetic_v<V>) {
      fmt::format_to(std::back_inserter(row_), "{}", +v);
    } else {
      // Bounded strings: quoted, with quotes doubled (RFC 4180).
      row_ += '"';
      for (char c : v.view()) {
        if (c == '"') row_ += '"';
        row_ += c;
      }
      row_ += '"';
    }
  }

  std::string row_;
};

}  // namespace omni::fly

#endif
