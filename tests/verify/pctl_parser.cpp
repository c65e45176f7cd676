// The PCTL parser: every construct of PRISM's property syntax that dtplan supports
// parses into the expected tree and prints back to text that parses to the same tree;
// malformed properties fail with the column of the offending token and what was expected.
#include <dtplan/verify/pctl_parser.hpp>

#include <doctest/doctest.h>

#include <string>

using namespace dtplan;
using namespace dtplan::pctl;
using kind = state_formula::kind;
using path_kind = path_formula::kind;

namespace {
// Parse, print, parse again: the printed form must be a fixed point.
property round_trip(const std::string& text) {
  const property p = parse(text);
  const std::string printed = to_string(p);
  const property again = parse(printed);
  CHECK(to_string(again) == printed);
  return p;
}
}  // namespace

TEST_CASE("pctl: P=? with F, G, X, U and their step bounds") {
  {
    const property p = round_trip("P=? [ F \"target\" ]");
    REQUIRE(p.formula->op == kind::probability);
    CHECK(p.is_query());
    CHECK(p.formula->cmp == comparison::query);
    CHECK(p.formula->path.op == path_kind::until);
    CHECK(p.formula->path.eventually);
    CHECK(p.formula->path.left->op == kind::constant);
    CHECK(p.formula->path.left->value);
    CHECK(p.formula->path.right->op == kind::label);
    CHECK(p.formula->path.right->name == "target");
    CHECK_FALSE(p.formula->path.bound);
    CHECK(p.formula->path.right->column == 9);
  }
  {
    const property p = round_trip("P=?[F<=20 \"collision\"]");
    CHECK(p.formula->path.bound == 20u);
  }
  {
    const property p = round_trip("P=? [ F<5 \"a\" ]");  // strict: at most 4 steps
    CHECK(p.formula->path.bound == 4u);
  }
  {
    const property p = round_trip("P=? [ G !\"collision\" ]");
    CHECK(p.formula->path.op == path_kind::globally);
    CHECK(p.formula->path.right->op == kind::negation);
  }
  CHECK(round_trip("P=? [ G<=7 \"safe\" ]").formula->path.bound == 7u);
  CHECK(round_trip("P=? [ X \"goal\" ]").formula->path.op == path_kind::next);
  {
    const property p = round_trip("P=? [ \"safe\" U \"goal\" ]");
    CHECK(p.formula->path.op == path_kind::until);
    CHECK_FALSE(p.formula->path.eventually);
    CHECK(p.formula->path.left->name == "safe");
    CHECK(p.formula->path.right->name == "goal");
  }
  CHECK(round_trip("P=? [ \"safe\" U<=10 \"goal\" ]").formula->path.bound == 10u);
  CHECK(round_trip("P=? [ !\"collision\" U \"goal\" | \"miss\" ]").formula->path.right->op == kind::disjunction);
}

TEST_CASE("pctl: every comparison of P and R, and their bounds") {
  const auto check_cmp = [](const char* text, comparison c, double bound) {
    const property p = round_trip(text);
    CHECK_FALSE(p.is_query());
    CHECK(p.formula->cmp == c);
    CHECK(p.formula->bound == bound);
  };
  check_cmp("P<0.5 [ F \"a\" ]", comparison::less, 0.5);
  check_cmp("P<=0.01 [ F<=20 \"collision\" ]", comparison::less_equal, 0.01);
  check_cmp("P>0 [ F \"a\" ]", comparison::greater, 0.0);
  check_cmp("P>=1 [ F \"a\" ]", comparison::greater_equal, 1.0);
  check_cmp("P>=.95 [ F \"a\" ]", comparison::greater_equal, 0.95);
  check_cmp("P<=1e-3 [ F \"a\" ]", comparison::less_equal, 1e-3);
  check_cmp("R<=12.5 [ F \"goal\" ]", comparison::less_equal, 12.5);
  check_cmp("R>3 [ C<=4 ]", comparison::greater, 3.0);
  CHECK(parse("P = ? [ F \"a\" ]").is_query());  // "=?" may be spaced
}

TEST_CASE("pctl: reward operators and structure names") {
  {
    const property p = round_trip("R=? [ F \"done\" ]");
    REQUIRE(p.formula->op == kind::reward);
    CHECK(p.is_query());
    CHECK(p.formula->reward.op == reward_formula::kind::reachability);
    CHECK(p.formula->reward.target->name == "done");
    CHECK(p.formula->name.empty());
  }
  {
    const property p = round_trip("R{\"coin_flips\"}=? [ F \"done\" ]");
    CHECK(p.formula->name == "coin_flips");
  }
  {
    const property p = round_trip("R{2}=? [ C<=15 ]");
    CHECK(p.formula->reward_index == 2u);
    CHECK(p.formula->reward.op == reward_formula::kind::cumulative);
    CHECK(p.formula->reward.steps == 15u);
  }
  {
    const property p = round_trip("R=? [ I=3 ]");
    CHECK(p.formula->reward.op == reward_formula::kind::instantaneous);
    CHECK(p.formula->reward.steps == 3u);
  }
}

TEST_CASE("pctl: Boolean structure, precedence, parentheses, nesting") {
  {
    // & binds tighter than |, which binds tighter than =>; => is right associative.
    const property p = round_trip("\"a\" | \"b\" & \"c\" => \"d\" => \"e\"");
    REQUIRE(p.formula->op == kind::implication);
    CHECK(p.formula->left->op == kind::disjunction);
    CHECK(p.formula->left->right->op == kind::conjunction);
    CHECK(p.formula->right->op == kind::implication);
  }
  {
    const property p = round_trip("(\"a\" | \"b\") & !(\"c\")");
    REQUIRE(p.formula->op == kind::conjunction);
    CHECK(p.formula->left->op == kind::disjunction);
    CHECK(p.formula->right->op == kind::negation);
    CHECK(p.formula->right->left->op == kind::label);
  }
  CHECK(round_trip("\"a\" <=> !\"b\"").formula->op == kind::equivalence);
  CHECK(round_trip("true").formula->value);
  CHECK_FALSE(round_trip("false").formula->value);
  CHECK(round_trip("!!true").formula->left->op == kind::negation);
  {
    // Nested state formulas: a bounded P inside a path and inside Boolean operators.
    const property p = round_trip("P=? [ F P>=0.5 [ X \"goal\" ] & !\"collision\" ]");
    const auto& target = *p.formula->path.right;
    REQUIRE(target.op == kind::conjunction);
    CHECK(target.left->op == kind::probability);
    CHECK(target.left->cmp == comparison::greater_equal);
    CHECK(target.left->column == 9);
  }
  CHECK(round_trip("P>=0.9 [ F \"goal\" ] & P<=0.01 [ F \"collision\" ]").formula->op == kind::conjunction);
  CHECK(round_trip("P=? [ G P<1 [ F<=2 \"x\" ] ]").formula->path.op == path_kind::globally);
  CHECK(round_trip("R=? [ F P>0 [ X \"a\" ] ]").formula->reward.target->op == kind::probability);
  // A property name and comments as in PRISM's .props files.
  CHECK(parse("\"safety\": P<=0.01 [ F \"collision\" ] // the paper's threshold").formula->op == kind::probability);
  CHECK(parse("P=?\n[ F\n\"a\" ]").formula->path.right->name == "a");
}

namespace {
struct malformed {
  const char* text;
  std::size_t column;
  const char* fragment;  // part of the message
};

// Each malformed property with the column of the error and a fragment of its message.
const malformed cases[] = {
    {"", 1, "expected a property such as P=? [ F \"goal\" ]"},
    {"P=?", 4, "expected '[' to open the path formula"},
    {"P=? [ F ]", 9, "expected a state formula after the path operator"},
    {"P=? [ F \"a\"", 12, "expected ']' to close the path formula opened after P at column 1"},
    {"P=? F \"a\"", 5, "found 'F'"},
    {"P<=1.5 [ F \"a\" ]", 4, "expected a probability bound in [0, 1]"},
    {"P<= [ F \"a\" ]", 5, "expected a number after '<='"},
    {"P=? [ F<=-1 \"a\" ]", 10, "a PCTL token"},
    {"P=? [ F<=2.5 \"a\" ]", 10, "expected a step count (a non-negative integer)"},
    {"P=? [ X ]", 9, "expected a state formula after the path operator"},
    {"P=? [ \"a ]", 7, "the label's quote is not closed"},
    {"P=? [ \"a\" U ]", 13, "expected a state formula after the path operator"},
    {"P=? [ \"a\" ]", 11, "expected U (or a path operator X, F, G before the state formula)"},
    {"R=? [ C ]", 9, "expected '<=' after C"},
    {"R=? [ C<=x ]", 10, "expected a step count"},
    {"R{coin}=? [ F \"a\" ]", 3, "expected a reward structure name in double quotes or its index"},
    {"Pmax=? [ F \"a\" ]", 1, "min and max are for MDPs"},
    {"P=? [ F \"a\" ] extra", 15, "expected the end of the property"},
    {"(\"a\" & \"b\"", 11, "expected ')' to close the '(' at column 1"},
    {"\"a\" &", 6, "expected a state formula"},
    {"P=? [ F \"\" ]", 9, "expected a label name between the quotes"},
    {"goal", 1, "labels are written in quotes, e.g. \"goal\""},
    {"P=? [ F \"a\" U \"b\" ]", 13, "one temporal operator per P[ ... ]"},
    {"P=? [ F P=? [ F \"a\" ] ]", 9, "=? may only be the outermost operator"},
    {"\"a\" & R=? [ F \"b\" ]", 7, "=? may only be the outermost operator"},
    {"P=? [ F>=3 \"a\" ]", 8, "lower and interval time bounds are not supported"},
    {"P=? [ F<0 \"a\" ]", 9, "expected a bound of at least 1 after '<'"},
    {"P=? [ X<=2 \"a\" ]", 8, "X takes no step bound"},
    {"R=? [ I \"a\" ]", 9, "expected '=' after I"},
    {"R=? [ G \"a\" ]", 7, "expected a reward formula: F, C<=k or I=k"},
    {"R<-1 [ F \"a\" ]", 3, "expected a PCTL token"},
    {"R [ F \"a\" ]", 3, "expected =? or a comparison"},
    {"R{0}=? [ C<=1 ]", 3, "expected a reward structure index from 1"},
    {"P=? [ F \"a\" @ ]", 13, "expected a PCTL token"},
    {"S=? [ \"a\" ]", 1, "the S operator is not supported"},
    {"F \"a\"", 1, "F is a path operator: write it inside P[ ... ]"},
    {"\"a\" U \"b\"", 5, "U is a path operator"},
    {"P~0.5 [ F \"a\" ]", 2, "expected a PCTL token"},
};
}  // namespace

TEST_CASE("pctl: malformed properties name the column and what was expected") {
  static_assert(std::size(cases) >= 20);
  for (const malformed& c : cases) {
    CAPTURE(c.text);
    bool thrown = false;
    try {
      (void)parse(c.text);
    } catch (const error& e) {
      thrown = true;
      CAPTURE(e.what());
      CHECK(e.where().file == "property");
      CHECK(e.where().line == 1);
      CHECK(e.where().column == c.column);
      CHECK(std::string(e.what()).find(c.fragment) != std::string::npos);
      CHECK(std::string(e.what()).starts_with("property:1:" + std::to_string(c.column) + ": "));
    }
    CHECK(thrown);
  }
}

TEST_CASE("pctl: hostile nesting is refused, not a stack overflow") {
  const std::string deep = std::string(100000, '(') + "true" + std::string(100000, ')');
  CHECK_THROWS_WITH_AS((void)parse(deep), doctest::Contains("at most 256 nested sub-formulas"), error);
  const std::string negations = std::string(100000, '!') + "true";
  CHECK_THROWS_AS((void)parse(negations), error);
}
