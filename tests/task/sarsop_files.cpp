// The files `dtplan generate` writes use only what SARSOP's parsers accept (shared/facts:
// pomdp-syntax.md, the Cassandra lexer and grammar SARSOP ships; sarsop.md, the quirks that make
// pomdpsol reject or abort on a file that parses), and read back through dtplan's own readers to
// the identical model. SARSOP's pomdpsol itself is not run here (it is not installable on this
// machine): the check is against its documented lexer, grammar and quirks.
#include "../support.hpp"

#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/pomdpx.hpp>
#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/catch_task.hpp>

#include <doctest/doctest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

using namespace dtplan;

namespace {

namespace fs = std::filesystem;

fs::path config_dir() { return test::data_dir() / ".." / ".." / "examples" / "icub_catch" / "configs"; }
fs::path tool() { return fs::path(DTPLAN_TEST_BINARY_DIR) / ".." / "bin" / "dtplan"; }
fs::path scratch() {
  const fs::path d = fs::path(DTPLAN_TEST_BINARY_DIR) / "task_sarsop_files";
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Writes `out` from `config` the way users do: with `dtplan generate` when the tool is built,
/// else with the library calls that command makes (so the check still runs in a tests-only build).
void generate(const fs::path& config, const fs::path& out) {
  if (fs::exists(tool())) {
    const std::string cmd = "'" + tool().string() + "' generate '" + config.string() + "' '" + out.string() + "' >/dev/null 2>&1";
    const int status = std::system(cmd.c_str());
    REQUIRE(WIFEXITED(status));
    REQUIRE(WEXITSTATUS(status) == 0);
    return;
  }
  const task_config c = read_task_config(config);
  if (c.model == "pomdp") {
    const sparse_pomdp p = with_task(c, [](const auto& t) {
      if constexpr (Pomdp<std::decay_t<decltype(t)>>) return materialise(t, {.names = true});
      else return sparse_pomdp{};
    });
    out.extension() == ".pomdpx" ? write_pomdpx(p, out) : write_pomdp(p, out);
  } else {
    const sparse_pomdp p = fully_observable(with_task_mdp(c, [](const auto& t) { return materialise(t, {.names = true}); }));
    out.extension() == ".pomdpx" ? write_pomdpx(p, out) : write_pomdp(p, out);
  }
}

/// The tables the configuration describes, built in-process (the truth the files must encode).
sparse_pomdp expected_model(const fs::path& config) {
  const task_config c = read_task_config(config);
  if (c.model == "pomdp")
    return with_task(c, [](const auto& t) {
      if constexpr (Pomdp<std::decay_t<decltype(t)>>) return materialise(t, {.names = true});
      else return sparse_pomdp{};
    });
  return fully_observable(with_task_mdp(c, [](const auto& t) { return materialise(t, {.names = true}); }));
}

// ---- Cassandra's lexer as SARSOP ships it (pomdp_spec.l; facts pomdp-syntax.md "Lexical") ----

enum class tok { name, number, colon, star, minus, plus };
struct token {
  tok kind;
  std::string text;
  std::size_t line;
};

/// Tokens: identifiers Letter (Digit|Letter|'-'|'_')*, unsigned numbers Digit+ ("." Digit* Exp? | Exp)?,
/// ':', '*', and the signs as their own tokens; '#' comments to the end of the line. Anything else
/// (".5", a stray character) is a lexical error, reported with its line.
std::vector<token> lex(const std::string& text, std::vector<std::string>& errors) {
  std::vector<token> out;
  std::size_t i = 0, line = 1;
  const auto digit = [&](std::size_t k) { return k < text.size() && std::isdigit(static_cast<unsigned char>(text[k])); };
  const auto letter = [&](std::size_t k) { return k < text.size() && std::isalpha(static_cast<unsigned char>(text[k])); };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') { ++line; ++i; continue; }
    if (c == ' ' || c == '\t' || c == '\r') { ++i; continue; }
    if (c == '#') { while (i < text.size() && text[i] != '\n') ++i; continue; }
    if (c == ':') { out.push_back({tok::colon, ":", line}); ++i; continue; }
    if (c == '*') { out.push_back({tok::star, "*", line}); ++i; continue; }
    if (c == '-') { out.push_back({tok::minus, "-", line}); ++i; continue; }
    if (c == '+') { out.push_back({tok::plus, "+", line}); ++i; continue; }
    if (letter(i)) {
      std::size_t j = i + 1;
      while (j < text.size() && (letter(j) || digit(j) || text[j] == '-' || text[j] == '_')) ++j;
      out.push_back({tok::name, text.substr(i, j - i), line});
      i = j;
      continue;
    }
    if (digit(i)) {
      std::size_t j = i;
      while (digit(j)) ++j;
      if (j < text.size() && text[j] == '.') {
        ++j;
        while (digit(j)) ++j;
      }
      if (j < text.size() && (text[j] == 'e' || text[j] == 'E')) {
        std::size_t k = j + 1;
        if (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
        if (!digit(k)) { errors.push_back("line " + std::to_string(line) + ": bad exponent"); return out; }
        while (digit(k)) ++k;
        j = k;
      }
      if (letter(j) || text[j] == '_') { errors.push_back("line " + std::to_string(line) + ": number glued to a name"); return out; }
      out.push_back({tok::number, text.substr(i, j - i), line});
      i = j;
      continue;
    }
    errors.push_back("line " + std::to_string(line) + ": character '" + std::string(1, c) + "' is not in the lexer");
    return out;
  }
  return out;
}

const std::set<std::string> reserved{"T", "O", "R", "discount", "values", "states", "actions", "observations", "start",
                                     "reward", "cost", "uniform", "identity", "reset", "include", "exclude"};

/// What the checker found in a .pomdp file.
struct pomdp_check {
  std::vector<std::string> errors;
  double discount = -1;
  std::string values;
  std::size_t states = 0, actions = 0, observations = 0, t_entries = 0, o_entries = 0, r_entries = 0;
};

/// Checks the statements SARSOP's grammar accepts, in the forms dtplan writes: the preamble
/// (discount, values reward|cost, states/actions/observations as a count or a name list),
/// `start:` as uniform or |S| numbers, `T: a : s : s' p`, `O: a : s' : o p` and
/// `R: a : s : s'|* : o|* [sign] v` with declared names (or indices) or `*`; then SARSOP's quirks:
/// discount < 1, a start vector summing to 1 (tight: pomdpsol's "min_ratio > 1" on 0.999999), and
/// every T and O row summing to 1.
pomdp_check check_pomdp_text(const std::string& text) {
  pomdp_check r;
  const std::vector<token> t = lex(text, r.errors);
  if (!r.errors.empty()) return r;
  std::size_t i = 0;
  std::map<std::string, std::size_t> state_ids, action_ids, obs_ids;
  const auto fail = [&](const std::string& what) {
    r.errors.push_back("line " + std::to_string(i < t.size() ? t[i].line : 0) + ": " + what);
  };
  const auto at = [&](tok k, const char* text_ = nullptr) {
    return i < t.size() && t[i].kind == k && (text_ == nullptr || t[i].text == text_);
  };
  const auto keyword = [&](const std::string& k) {
    return i + 1 < t.size() && t[i].kind == tok::name && t[i].text == k && t[i + 1].kind == tok::colon;
  };
  const auto number_value = [&](double& v) {
    double sign = 1;
    if (at(tok::minus)) sign = -1, ++i;
    else if (at(tok::plus)) ++i;
    if (!at(tok::number)) return false;
    v = sign * std::strtod(t[i].text.c_str(), nullptr);
    ++i;
    return true;
  };
  const auto declaration = [&](std::map<std::string, std::size_t>& ids, std::size_t& count) {
    i += 2;
    if (at(tok::number)) {
      count = std::stoul(t[i].text);
      ++i;
      return;
    }
    while (at(tok::name) && !(i + 1 < t.size() && t[i + 1].kind == tok::colon)) {
      if (reserved.count(t[i].text)) fail("reserved word '" + t[i].text + "' used as a name");
      if (!ids.emplace(t[i].text, count).second) fail("name '" + t[i].text + "' declared twice");
      ++count;
      ++i;
    }
    if (count == 0) fail("empty declaration");
  };
  // Preamble, in any order.
  bool have_discount = false, have_values = false;
  while (i < t.size()) {
    if (keyword("discount")) {
      i += 2;
      if (!number_value(r.discount)) fail("discount without a number");
      have_discount = true;
    } else if (keyword("values")) {
      i += 2;
      if (!at(tok::name) || (t[i].text != "reward" && t[i].text != "cost")) fail("values: neither reward nor cost");
      else r.values = t[i++].text;
      have_values = true;
    } else if (keyword("states")) {
      declaration(state_ids, r.states);
    } else if (keyword("actions")) {
      declaration(action_ids, r.actions);
    } else if (keyword("observations")) {
      declaration(obs_ids, r.observations);
    } else {
      break;
    }
  }
  if (!have_discount) fail("no discount: line");
  if (!have_values) fail("no values: line");
  if (!(r.discount > 0 && r.discount < 1)) fail("discount not in (0, 1): pomdpsol asserts discount < 1");
  if (r.states == 0 || r.actions == 0 || r.observations == 0) fail("states, actions or observations missing");
  const auto ref = [&](const std::map<std::string, std::size_t>& ids, std::size_t count, bool star_ok, long& out) {
    if (at(tok::star) && star_ok) { out = -1; ++i; return true; }
    if (at(tok::name)) {
      auto it = ids.find(t[i].text);
      if (it == ids.end()) { fail("undeclared name '" + t[i].text + "'"); return false; }
      out = static_cast<long>(it->second);
      ++i;
      return true;
    }
    if (at(tok::number) && t[i].text.find_first_not_of("0123456789") == std::string::npos) {
      out = std::stol(t[i].text);
      ++i;
      if (static_cast<std::size_t>(out) >= count) { fail("index out of range"); return false; }
      return true;
    }
    fail("expected a name, an index or *");
    return false;
  };
  const auto colon = [&] {
    if (!at(tok::colon)) { fail("expected ':'"); return false; }
    ++i;
    return true;
  };
  std::map<std::pair<long, long>, double> t_rows, o_rows;
  std::set<std::tuple<long, long, long>> t_seen, o_seen;
  while (i < t.size() && r.errors.size() < 10) {
    if (keyword("start")) {
      i += 2;
      if (at(tok::name, "uniform")) { ++i; continue; }
      double sum = 0, v = 0;
      std::size_t n = 0;
      while (i < t.size() && (at(tok::number) || at(tok::minus)) && number_value(v)) {
        if (v < 0) fail("negative start probability");
        sum += v;
        ++n;
      }
      if (n != r.states) fail("start vector has " + std::to_string(n) + " entries for " + std::to_string(r.states) + " states");
      if (std::abs(sum - 1.0) > 1e-12) fail("start vector sums to " + std::to_string(sum) + ", not exactly 1");
      continue;
    }
    const bool is_t = keyword("T"), is_o = keyword("O"), is_r = keyword("R");
    if (!is_t && !is_o && !is_r) { fail("unexpected token '" + t[i].text + "'"); break; }
    i += 2;
    long a = 0, x = 0, y = 0, z = 0;
    double v = 0;
    if (is_t) {
      if (!(ref(action_ids, r.actions, true, a) && colon() && ref(state_ids, r.states, true, x) && colon() &&
            ref(state_ids, r.states, true, y) && number_value(v))) {
        fail("malformed statement");
        break;
      }
      if (a < 0 || x < 0 || y < 0) fail("dtplan writes no wildcard in T");  // row sums below assume none
      if (!(v >= 0 && v <= 1)) fail("T probability outside [0, 1]");
      if (!t_seen.insert({a, x, y}).second) fail("T entry repeated (a later one overrides the earlier)");
      t_rows[{a, x}] += v;
      ++r.t_entries;
    } else if (is_o) {
      if (!(ref(action_ids, r.actions, true, a) && colon() && ref(state_ids, r.states, true, x) && colon() &&
            ref(obs_ids, r.observations, true, y) && number_value(v))) {
        fail("malformed statement");
        break;
      }
      if (a < 0 || x < 0 || y < 0) fail("dtplan writes no wildcard in O");
      if (!(v >= 0 && v <= 1)) fail("O probability outside [0, 1]");
      if (!o_seen.insert({a, x, y}).second) fail("O entry repeated");
      o_rows[{a, x}] += v;
      ++r.o_entries;
    } else {
      if (!(ref(action_ids, r.actions, true, a) && colon() && ref(state_ids, r.states, true, x) && colon() &&
            ref(state_ids, r.states, true, y) && colon() && ref(obs_ids, r.observations, true, z) && number_value(v))) {
        fail("malformed statement");
        break;
      }
      ++r.r_entries;
    }
  }
  if (t_rows.size() != r.actions * r.states) fail("some (a, s) has no transition row");
  for (const auto& [row, sum] : t_rows)
    if (std::abs(sum - 1.0) > 1e-12) { fail("a T row sums to " + std::to_string(sum)); break; }
  if (o_rows.size() != r.actions * r.states) fail("some (a, s') has no observation row");
  for (const auto& [row, sum] : o_rows)
    if (std::abs(sum - 1.0) > 1e-12) { fail("an O row sums to " + std::to_string(sum)); break; }
  return r;
}

/// The two models are the same tables: counts, discount, start, every T, O and R entry bit for bit.
void check_identical(const sparse_pomdp& a, const sparse_pomdp& b) {
  REQUIRE(a.num_states() == b.num_states());
  REQUIRE(a.num_actions() == b.num_actions());
  REQUIRE(a.num_observations() == b.num_observations());
  CHECK(a.discount() == b.discount());
  const auto& ia = a.initial_distribution();
  const auto& ib = b.initial_distribution();
  REQUIRE(ia.size() == ib.size());
  for (std::size_t k = 0; k < ia.size(); ++k) {
    CHECK(ia.index(k) == ib.index(k));
    CHECK(ia.probability(k) == ib.probability(k));
  }
  std::size_t differences = 0;
  for (action_index u = 0; u < a.num_actions(); ++u)
    for (state_index s = 0; s < a.num_states(); ++s) {
      differences += a.reward(s, u) != b.reward(s, u);
      const auto ta = a.transition(s, u), tb = b.transition(s, u);
      if (ta.size() != tb.size()) { ++differences; continue; }
      for (std::size_t k = 0; k < ta.size(); ++k)
        differences += ta.index(k) != tb.index(k) || ta.probability(k) != tb.probability(k);
      const auto oa = a.observation(u, s), ob = b.observation(u, s);
      if (oa.size() != ob.size()) { ++differences; continue; }
      for (std::size_t k = 0; k < oa.size(); ++k)
        differences += oa.index(k) != ob.index(k) || oa.probability(k) != ob.probability(k);
    }
  CHECK(differences == 0);
}

/// A small moving-ball MDP configuration with every term active (noise, the human arm, rewards).
fs::path small_mdp_config() {
  std::string text = slurp(config_dir() / "fig6_arm_s2.json");
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  };
  // 4 x 1 x 4 cells around the ball's line, 5 samples.
  replace("\"min\": [-0.13, 0.57, 0.22]", "\"min\": [-0.07, 0.57, 0.30]");
  replace("\"max\": [0.13, 0.61, 0.48]", "\"max\": [-0.01, 0.57, 0.36]");
  replace("\"samples\": 9", "\"samples\": 5");
  replace("\"hand\": [0.13, 0.61, 0.48]", "\"hand\": [-0.01, 0.57, 0.36]");
  const fs::path p = scratch() / "small_arm_s2.json";
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST_CASE("generated .pomdp files use only what SARSOP's parser accepts and read back identically") {
  for (const fs::path& config : {small_mdp_config(), config_dir() / "fig6_pomdp_static.json"}) {
    CAPTURE(config.string());
    const fs::path out = scratch() / (config.stem().string() + ".pomdp");
    generate(config, out);
    const pomdp_check c = check_pomdp_text(slurp(out));
    for (const auto& e : c.errors) FAIL_CHECK(e);
    CHECK(c.values == "reward");
    const sparse_pomdp expected = expected_model(config);
    CHECK(c.states == expected.num_states());
    CHECK(c.actions == expected.num_actions());
    CHECK(c.observations == expected.num_observations());
    CHECK(c.t_entries == expected.num_transitions());
    CHECK(c.o_entries == expected.num_observation_entries());
    CHECK(c.r_entries > 0);
    check_identical(read_pomdp(out), expected);
  }
}

TEST_CASE("generated .pomdpx files have SARSOP's version, a discount below 1, plain numbers, and read back identically") {
  for (const fs::path& config : {small_mdp_config(), config_dir() / "fig6_pomdp_static.json"}) {
    CAPTURE(config.string());
    const fs::path out = scratch() / (config.stem().string() + ".pomdpx");
    generate(config, out);
    const std::string text = slurp(out);
    // SARSOP's examples and reader are POMDPX version 1.0 (pomdpconvert's "0.1" is what users
    // report failing to load: sarsop.md).
    CHECK(text.find("<pomdpx version=\"1.0\"") != std::string::npos);
    const auto d0 = text.find("<Discount>"), d1 = text.find("</Discount>");
    REQUIRE(d0 != std::string::npos);
    REQUIRE(d1 != std::string::npos);
    const double discount = std::strtod(text.substr(d0 + 10, d1 - d0 - 10).c_str(), nullptr);
    CHECK(discount > 0.0);
    CHECK(discount < 1.0);
    // Every table value is a plain finite decimal that strtod reads whole.
    std::size_t values = 0, bad = 0;
    for (const char* tag : {"<ProbTable>", "<ValueTable>"}) {
      const std::string open = tag, close = "</" + open.substr(1);
      for (auto p = text.find(open); p != std::string::npos; p = text.find(open, p + 1)) {
        const auto e = text.find(close, p);
        REQUIRE(e != std::string::npos);
        std::istringstream cells(text.substr(p + open.size(), e - p - open.size()));
        for (std::string cell; cells >> cell;) {
          if (cell == "uniform" || cell == "identity") continue;
          char* end = nullptr;
          const double v = std::strtod(cell.c_str(), &end);
          bad += *end != '\0' || !std::isfinite(v);
          ++values;
        }
      }
    }
    CHECK(values > 0);
    CHECK(bad == 0);
    check_identical(read_pomdpx(out), expected_model(config));
  }
}

TEST_CASE("the SARSOP-syntax checker itself rejects what SARSOP rejects") {
  const std::string good = "discount: 0.95\nvalues: reward\nstates: a b\nactions: x\nobservations: o\n"
                           "start:\n0.5 0.5\nT: x : a : a 1\nT: x : b : b 1\nO: x : a : o 1\nO: x : b : o 1\n"
                           "R: x : a : * : * -1.5\n";
  CHECK(check_pomdp_text(good).errors.empty());
  const auto rejects = [&](const std::string& from, const std::string& to) {
    std::string bad = good;
    bad.replace(bad.find(from), from.size(), to);
    return !check_pomdp_text(bad).errors.empty();
  };
  CHECK(rejects("values: reward", "values: rewards"));         // ejs4-7: syntax error
  CHECK(rejects("discount: 0.95", "discount: 1"));             // pomdpsol asserts discount < 1
  CHECK(rejects("discount: 0.95\n", ""));                      // no discount line
  CHECK(rejects("0.5 0.5", "0.333333 0.666666"));              // start not summing to 1: min_ratio > 1
  CHECK(rejects("-1.5", ".5"));                                // '.5' is not a number in the lexer
  CHECK(rejects("-1.5", "inf"));                               // nor is inf
  CHECK(rejects("states: a b", "states: a start"));            // reserved word as a name
  CHECK(rejects("T: x : b : b 1", "T: x : b : a 0.9"));        // a row not summing to 1
  CHECK(rejects("T: x : b : b 1", "T: x : a : a 1"));          // a repeated entry overrides, row b missing
}
