#pragma once
/// \file
/// Internal: what the XML readers of io/ (POMDPX, APPL policies) share: the document read by
/// Boost.PropertyTree with its syntax errors located, trimming of element text, and errors that
/// name the element (the property tree keeps no line numbers past the syntax).
#include <dtplan/core/error.hpp>

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <sstream>
#include <string>
#include <string_view>
#include <utility>

namespace dtplan::io_detail {

/// The element tree of `text`; malformed XML is an `error` at the parser's line.
inline boost::property_tree::ptree read_xml_tree(std::string_view text, const std::string& file, std::string hint = {}) {
  boost::property_tree::ptree doc;
  try {
    std::istringstream in{std::string(text)};
    boost::property_tree::read_xml(in, doc);
  } catch (const boost::property_tree::xml_parser_error& e) {
    throw error({.message = "malformed XML: " + e.message(), .where = source_location{.file = file, .line = e.line()},
                 .hint = std::move(hint)});
  }
  return doc;
}

/// `s` without leading and trailing white space.
inline std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

/// An error "in <element>: message" of `file`.
[[noreturn]] inline void fail_in_element(const std::string& file, const std::string& element, std::string message,
                                         std::string expected = {}, std::string found = {}, std::string hint = {}) {
  throw error({.message = "in " + element + ": " + std::move(message), .where = source_location{.file = file},
               .expected = std::move(expected), .found = std::move(found), .hint = std::move(hint)});
}

}  // namespace dtplan::io_detail
