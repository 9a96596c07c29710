#include "yaml_document.hpp"

#include <cctype>
#include <sstream>
#include <string_view>

namespace omni::model::detail {
namespace {

bool is_marker(std::string_view line, std::string_view marker) {
  return line.starts_with(marker) &&
         (line.size() == marker.size() ||
          std::isspace(static_cast<unsigned char>(line[marker.size()])) != 0);
}

bool holds_content(std::string_view text) {
  const std::size_t start = text.find_first_not_of(" \t\r");
  return start != std::string_view::npos && text[start] != '#';
}

struct DocumentScan {
  bool has_content = false;
  bool has_second_document = false;
};

// yaml-cpp 0.7's LoadAll can loop forever, allocating, on some malformed input (a line that
// starts with a comma; fixed upstream in 2024). So the file is parsed with Load, which reads
// only the first document, and a second one is found here instead. Document markers are
// reliable at column 0: YAML forbids them inside scalars there.
DocumentScan scan_documents(const std::string& text) {
  DocumentScan scan;
  bool first_document_ended = false;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.starts_with("%")) continue;  // a directive
    const bool starts_document = is_marker(line, "---");
    const bool ends_document = is_marker(line, "...");
    if (starts_document && scan.has_content) first_document_ended = true;
    if (ends_document) {
      first_document_ended = scan.has_content || first_document_ended;
      continue;
    }
    const std::string_view rest =
        starts_document ? std::string_view(line).substr(3) : std::string_view(line);
    if (!holds_content(rest)) continue;
    if (first_document_ended) scan.has_second_document = true;
    scan.has_content = true;
  }
  return scan;
}

}  // namespace

YAML::Node load_single_document(const FieldReader& reader, const std::string& text,
                                std::string_view expected) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& error) {
    const std::string where = error.mark.is_null()
                                  ? std::string()
                                  : " at line " + std::to_string(error.mark.line + 1) +
                                        ", column " + std::to_string(error.mark.column + 1);
    reader.fail("", "malformed YAML" + where + ": " + error.msg);
  }
  const DocumentScan scan = scan_documents(text);
  if (!scan.has_content) reader.fail("", "is empty, expected " + std::string(expected));
  if (scan.has_second_document) {
    reader.fail("", "holds more than one YAML document (a second '---'), expected one");
  }
  if (root.IsNull())
    reader.fail("", "malformed YAML, or a null document: no map of keys could be read");
  return root;
}

}  // namespace omni::model::detail
