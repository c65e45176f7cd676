#pragma once
/// \file
/// Finite-state controllers as Graphviz `.dot`: `write_controller_dot` and `read_controller_dot`.
///
/// The file is a `digraph` that Graphviz draws as it is and dtplan reads back as a controller:
///
///     digraph policy_graph {
///       initial="n0";
///       n0 [action=0, label="n0: listen"];
///       n3 [action=2, open=true, shape=box, label="n3: open-right"];
///       n0 -> n1 [observation=0, probability=0.5, label="tiger-left 0.5"];
///     }
///
/// What the reader needs: each node an `action` attribute (an index), each edge an `observation`
/// attribute (an index); optionally `open=true` on a node whose successors are unknown, and the
/// graph attribute `initial` naming the start node (default: the first node declared). Every other
/// attribute (labels, shapes, probabilities) is for drawing and is skipped. The reader takes DOT's
/// statement syntax (`digraph`, `graph`/`node`/`edge` defaults, `a -> b -> c`, `[...]` lists,
/// `//`, `/* */` comments and `#` lines, quoted strings); subgraphs and undirected graphs are refused.
/// Errors name the file, line and column, and what was expected.
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/policy/finite_state_controller.hpp>

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace dtplan {

/// What `write_controller_dot` adds for drawing; every field may stay empty.
struct controller_dot_style {
  std::string graph_name = "controller";
  std::vector<std::string> action_names;       ///< by action index
  std::vector<std::string> observation_names;  ///< by observation index
  std::vector<std::string> node_notes;         ///< a second label line per node (e.g. its belief)
  std::vector<real> edge_probabilities;        ///< per edge, in the controller's order (node, then observation)
};

namespace io_detail {

inline std::string dot_quoted(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

inline std::string shortest_text(real x) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, r.ptr);
}

/// A token of DOT: an identifier, number or quoted string (`text` unquoted), or a punctuation mark.
struct dot_token {
  enum class kind { id, symbol, end } type = kind::end;
  std::string text;
  std::size_t line = 1, column = 1;
};

class dot_lexer {
 public:
  dot_lexer(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {}

  dot_token next() {
    skip_space_and_comments();
    dot_token t;
    t.line = line_, t.column = column_;
    if (pos_ >= text_.size()) return t;
    const char c = text_[pos_];
    if (c == '"') {
      t.type = dot_token::kind::id;
      advance();
      for (;;) {
        if (pos_ >= text_.size())
          throw error({.message = "unterminated quoted string", .where = source_location{file_, t.line, t.column},
                       .expected = "a closing '\"'"});
        const char d = text_[pos_];
        if (d == '"') break;
        if (d == '\\' && pos_ + 1 < text_.size() && (text_[pos_ + 1] == '"' || text_[pos_ + 1] == '\\')) {
          advance();
          t.text += text_[pos_];
        } else if (d == '\\' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n') {
          advance();  // a line continuation
        } else {
          t.text += d;
        }
        advance();
      }
      advance();
      return t;
    }
    if (is_id_char(c) || c == '-' || c == '.') {
      if (c == '-' && pos_ + 1 < text_.size() && (text_[pos_ + 1] == '>' || text_[pos_ + 1] == '-')) {
        t.type = dot_token::kind::symbol;
        t.text = text_.substr(pos_, 2);
        advance(), advance();
        return t;
      }
      t.type = dot_token::kind::id;
      while (pos_ < text_.size() && (is_id_char(text_[pos_]) || text_[pos_] == '.' || text_[pos_] == '-')) {
        if (text_[pos_] == '-' && pos_ + 1 < text_.size() && (text_[pos_ + 1] == '>' || text_[pos_ + 1] == '-')) break;
        t.text += text_[pos_];
        advance();
      }
      return t;
    }
    if (c == '{' || c == '}' || c == '[' || c == ']' || c == ';' || c == ',' || c == '=' || c == ':') {
      t.type = dot_token::kind::symbol;
      t.text = std::string(1, c);
      advance();
      return t;
    }
    throw error({.message = "unexpected character", .where = source_location{file_, t.line, t.column},
                 .expected = "an identifier, a quoted string, a number or one of { } [ ] ; , = ->",
                 .found = printable(c)});
  }

  [[nodiscard]] const std::string& file() const noexcept { return file_; }

 private:
  static bool is_id_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           static_cast<unsigned char>(c) >= 128;
  }
  static std::string printable(char c) {
    if (static_cast<unsigned char>(c) < 32 || c == 127) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "0x%02x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      return buffer;
    }
    return std::string("'") + c + "'";
  }
  void advance() {
    if (text_[pos_] == '\n') ++line_, column_ = 1;
    else ++column_;
    ++pos_;
  }
  // Only blanks before pos_ on its line: where DOT reads '#' as a preprocessor line to skip.
  [[nodiscard]] bool at_line_start() const {
    for (std::size_t k = pos_; k > 0; --k) {
      const char c = text_[k - 1];
      if (c == '\n') return true;
      if (c != ' ' && c != '\t' && c != '\r') return false;
    }
    return true;
  }
  void skip_space_and_comments() {
    for (;;) {
      while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\r' || text_[pos_] == '\n'))
        advance();
      if (pos_ >= text_.size()) return;
      if (text_[pos_] == '#' && at_line_start()) {
        while (pos_ < text_.size() && text_[pos_] != '\n') advance();
      } else if (text_.substr(pos_, 2) == "//") {
        while (pos_ < text_.size() && text_[pos_] != '\n') advance();
      } else if (text_.substr(pos_, 2) == "/*") {
        const std::size_t line = line_, column = column_;
        advance(), advance();
        while (pos_ < text_.size() && text_.substr(pos_, 2) != "*/") advance();
        if (pos_ >= text_.size())
          throw error({.message = "unterminated comment", .where = source_location{file_, line, column}, .expected = "a closing */"});
        advance(), advance();
      } else {
        return;
      }
    }
  }

  std::string_view text_;
  std::string file_;
  std::size_t pos_ = 0, line_ = 1, column_ = 1;
};

class dot_controller_reader {
 public:
  dot_controller_reader(std::string_view text, std::string file) : lexer_(text, std::move(file)) { shift(); }

  finite_state_controller read() {
    if (is_id("strict")) shift();
    if (is_id("graph")) fail("an undirected graph", "digraph", "a controller's edges have a direction");
    if (!is_id("digraph")) fail("the start of the graph", "digraph");
    shift();
    if (token_.type == dot_token::kind::id) shift();  // the graph's name
    expect("{");
    while (!is_symbol("}")) {
      if (token_.type == dot_token::kind::end) fail("the end of the file", "'}' closing the graph");
      statement();
      if (is_symbol(";") || is_symbol(",")) shift();
    }
    shift();
    if (token_.type != dot_token::kind::end) fail("text after the graph", "the end of the file");
    return build();
  }

 private:
  struct attribute {
    std::string value;
    dot_token at;  ///< where the value is
  };
  using attributes = std::map<std::string, attribute>;
  struct node_entry {
    dot_token at;  ///< first mention
    attributes attrs;
  };
  struct edge_entry {
    std::string from, to;
    dot_token at;
    attributes attrs;
  };

  void statement() {
    if (token_.type != dot_token::kind::id) {
      if (is_symbol("{")) fail("a subgraph", "a node, edge or attribute statement", "subgraphs are not read");
      fail("'" + token_.text + "'", "a node, edge or attribute statement");
    }
    const dot_token first = token_;
    shift();
    if (first.text == "subgraph") fail_at(first, "a subgraph", "a node, edge or attribute statement", "subgraphs are not read");
    if (first.text == "graph" || first.text == "node" || first.text == "edge") {
      attributes a = attribute_lists();
      if (first.text == "graph")
        if (const auto it = a.find("initial"); it != a.end()) initial_ = it->second;
      return;  // node and edge defaults carry only drawing attributes for dtplan
    }
    if (is_symbol("=")) {
      shift();
      const dot_token value = id("a value after '='");
      if (first.text == "initial") initial_ = {value.text, value};
      return;
    }
    skip_port();
    mention(first);
    if (!is_symbol("->")) {
      if (is_symbol("--")) fail("'--'", "'->'", "a controller is a digraph");
      attributes a = attribute_lists();
      for (auto& [k, v] : a) nodes_[first.text].attrs[k] = std::move(v);
      return;
    }
    std::vector<dot_token> chain{first};
    while (is_symbol("->")) {
      shift();
      if (is_symbol("{")) fail("a subgraph", "a node name after '->'", "subgraphs are not read");
      chain.push_back(id("a node name after '->'"));
      skip_port();
      mention(chain.back());
    }
    const attributes a = attribute_lists();
    for (std::size_t k = 0; k + 1 < chain.size(); ++k) edges_.push_back({chain[k].text, chain[k + 1].text, chain[k], a});
  }

  void skip_port() {
    while (is_symbol(":")) {
      shift();
      (void)id("a port name after ':'");
    }
  }

  void mention(const dot_token& t) {
    if (nodes_.find(t.text) == nodes_.end()) {
      nodes_.emplace(t.text, node_entry{t, {}});
      order_.push_back(t.text);
    }
  }

  attributes attribute_lists() {
    attributes a;
    while (is_symbol("[")) {
      shift();
      while (!is_symbol("]")) {
        const dot_token key = id("an attribute name or ']'");
        expect("=");
        const dot_token value = id("a value for attribute '" + key.text + "'");
        a[key.text] = {value.text, value};
        if (is_symbol(",") || is_symbol(";")) shift();
      }
      shift();
    }
    return a;
  }

  finite_state_controller build() {
    if (order_.empty()) fail_at(token_, "a graph without nodes", "at least one node with an action attribute");
    finite_state_controller c;
    std::map<std::string, controller_node> number;
    for (const std::string& name : order_) {
      const node_entry& n = nodes_.at(name);
      const auto it = n.attrs.find("action");
      if (it == n.attrs.end())
        fail_at(n.at, "node \"" + name + "\" without an action", "an attribute action=INDEX on the node",
                "every node of a controller plays an action");
      const auto a = static_cast<action_index>(index_value(it->second, "action"));
      bool open = false;
      if (const auto o = n.attrs.find("open"); o != n.attrs.end()) {
        if (o->second.value == "true") open = true;
        else if (o->second.value != "false") fail_at(o->second.at, "'" + o->second.value + "'", "open=true or open=false");
      }
      number[name] = c.add_node(a, open);
    }
    for (const edge_entry& e : edges_) {
      const auto it = e.attrs.find("observation");
      if (it == e.attrs.end())
        fail_at(e.at, "edge " + e.from + " -> " + e.to + " without an observation",
                "an attribute observation=INDEX on the edge");
      const auto o = static_cast<observation_index>(index_value(it->second, "observation"));
      if (c.successor(number[e.from], o))
        fail_at(e.at, "a second edge from \"" + e.from + "\" for observation " + std::to_string(o),
                "one edge per node and observation");
      c.add_edge(number[e.from], o, number[e.to]);
    }
    if (initial_) {
      const auto it = number.find(initial_->value);
      if (it == number.end()) fail_at(initial_->at, "initial node \"" + initial_->value + "\"", "the name of a node of the graph");
      c.set_initial(it->second);
    }
    return c;
  }

  std::uint32_t index_value(const attribute& a, const char* what) const {
    std::uint32_t x = 0;
    const auto r = std::from_chars(a.value.data(), a.value.data() + a.value.size(), x);
    if (a.value.empty() || r.ec != std::errc() || r.ptr != a.value.data() + a.value.size())
      fail_at(a.at, "'" + a.value + "'", std::string("a non-negative integer ") + what + " index");
    return x;
  }

  void shift() { token_ = lexer_.next(); }
  [[nodiscard]] bool is_id(std::string_view s) const { return token_.type == dot_token::kind::id && token_.text == s; }
  [[nodiscard]] bool is_symbol(std::string_view s) const {
    return token_.type == dot_token::kind::symbol && token_.text == s;
  }
  void expect(std::string_view s) {
    if (!is_symbol(s)) fail(describe(token_), "'" + std::string(s) + "'");
    shift();
  }
  dot_token id(const std::string& expected) {
    if (token_.type != dot_token::kind::id) fail(describe(token_), expected);
    dot_token t = token_;
    shift();
    return t;
  }
  static std::string describe(const dot_token& t) {
    if (t.type == dot_token::kind::end) return "the end of the file";
    return "'" + t.text + "'";
  }
  [[noreturn]] void fail(std::string found, std::string expected, std::string hint = {}) const {
    fail_at(token_, std::move(found), std::move(expected), std::move(hint));
  }
  [[noreturn]] void fail_at(const dot_token& at, std::string found, std::string expected, std::string hint = {}) const {
    throw error({.message = "cannot read the controller", .where = source_location{lexer_.file(), at.line, at.column},
                 .expected = std::move(expected), .found = std::move(found), .hint = std::move(hint)});
  }

  dot_lexer lexer_;
  dot_token token_;
  std::map<std::string, node_entry> nodes_;
  std::vector<std::string> order_;
  std::vector<edge_entry> edges_;
  std::optional<attribute> initial_;
};

}  // namespace io_detail

/// Writes `c` as a Graphviz digraph that `read_controller_dot` reads back (nodes n0, n1, ...).
inline void write_controller_dot(std::ostream& out, const finite_state_controller& c, const controller_dot_style& style = {}) {
  auto name_of = [](const std::vector<std::string>& names, std::uint32_t i) {
    return i < names.size() && !names[i].empty() ? names[i] : std::to_string(i);
  };
  out << "digraph " << io_detail::dot_quoted(style.graph_name) << " {\n";
  out << "  // a finite-state controller: node n plays its action; on observation o it moves along the edge o\n";
  out << "  initial=\"n" << c.initial() << "\";\n";
  for (controller_node n = 0; n < c.num_nodes(); ++n) {
    std::string label = "n" + std::to_string(n) + ": " + name_of(style.action_names, c.action(n));
    if (n < style.node_notes.size() && !style.node_notes[n].empty()) label += "\n" + style.node_notes[n];
    out << "  n" << n << " [action=" << c.action(n);
    if (c.is_open(n)) out << ", open=true, shape=box, style=dashed";
    if (n == c.initial()) out << ", peripheries=2";
    out << ", label=" << io_detail::dot_quoted(label) << "];\n";
  }
  std::size_t k = 0;
  for (controller_node n = 0; n < c.num_nodes(); ++n)
    for (const auto& e : c.edges(n)) {
      std::string label = name_of(style.observation_names, e.observation);
      out << "  n" << n << " -> n" << e.next << " [observation=" << e.observation;
      if (k < style.edge_probabilities.size()) {
        const std::string p = io_detail::shortest_text(style.edge_probabilities[k]);
        out << ", probability=" << p;
        label += " " + p;
      }
      out << ", label=" << io_detail::dot_quoted(label) << "];\n";
      ++k;
    }
  out << "}\n";
}

/// Parses a controller from DOT text; `file_name` is used in error messages.
[[nodiscard]] inline finite_state_controller parse_controller_dot(std::string_view text, const std::string& file_name = {}) {
  return io_detail::dot_controller_reader(text, file_name).read();
}

/// Reads a controller from a `.dot` file.
[[nodiscard]] inline finite_state_controller read_controller_dot(const std::filesystem::path& path) {
  const std::string text = io_detail::read_whole_file(path);
  return parse_controller_dot(text, path.string());
}

}  // namespace dtplan
