#pragma once
/// \file
/// Internal: the reader of Cassandra's `.pomdp` / `.mdp` format (io/cassandra.hpp is the API).
///
/// The grammar is the one of Cassandra's yacc grammar (pomdp-solve, shipped by ZMDP and APPL):
///
///     file      := preamble start? statement*
///     preamble  := ( discount: number | values: reward|cost
///                  | states: INT|name+ | actions: INT|name+ | observations: INT|name+ )*   (any order)
///     start     := start: (uniform | probability^|S| | state) | start include: state+ | start exclude: state+
///     statement := T: a : s : s' p | T: a : s (uniform|reset|p^|S|) | T: a (uniform|identity|p^(|S|·|S|))
///                | O: a : s' : o p | O: a : s' (uniform|p^|O|)    | O: a (uniform|p^(|S|·|O|))
///                | R: a : s : s' : o v | R: a : s : s' v^|O|      | R: a : s v^(|S|·|O|)
///
/// where a, s, s', o are names, indices or `*`. One header per part of it, under io/detail/:
/// cassandra_lexer.hpp (tokens, numbers, located errors), cassandra_preamble.hpp (`preamble` and
/// `start`, references to what they declare), cassandra_statements.hpp (`statement`: one parser for
/// T: and O:, one for R:), cassandra_tables.hpp (the override log and its packing into CSR, syntax-free)
/// and cassandra_rewards.hpp (R(s, a) as the expectation of the file's R). This header joins them.
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/io/cassandra_model.hpp>
#include <dtplan/io/detail/cassandra_diagnostics.hpp>
#include <dtplan/io/detail/cassandra_lexer.hpp>
#include <dtplan/io/detail/cassandra_preamble.hpp>
#include <dtplan/io/detail/cassandra_rewards.hpp>
#include <dtplan/io/detail/cassandra_statements.hpp>
#include <dtplan/io/detail/cassandra_tables.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/model/sparse_pomdp.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dtplan::io_detail {

class cassandra_parser {
 public:
  /// `release(p)`, when given, is called every 256 KiB with the position reached: the text before it
  /// (less a margin) is no longer needed (`mapped_text::release_before`).
  cassandra_parser(std::string_view text, std::string file, const cassandra_options& options,
                   std::function<void(const char*)> release = {})
      : diagnostics_{.file = std::move(file), .options = options}, in_(text, diagnostics_),
        release_(std::move(release)) {}

  cassandra_model parse() {
    parse_preamble(in_, pre_);
    if (in_.peek_is_name("start")) parse_start(in_, pre_);
    cassandra_statements statements(in_, pre_);
    const char* released_at = in_.position();
    constexpr std::ptrdiff_t release_every = std::ptrdiff_t{256} << 10;
    while (in_.peek().kind != tk::end) {
      statements.parse_statement();
      if (release_ && in_.position() - released_at >= release_every) release_(released_at = in_.position());
    }
    return build(statements);
  }

 private:
  cassandra_model build(cassandra_statements& statements) {
    const std::uint32_t n = pre_.num_states, na = pre_.num_actions;
    packed_table t = pack(statements.transitions, std::size_t{n} * na);
    check_rows(t, "T", diagnostics_, [&](std::size_t r) {
      return "action " + pre_.label(space::actions, static_cast<std::uint32_t>(r % na)) + ", state " +
             pre_.label(space::states, static_cast<std::uint32_t>(r / na));
    });
    std::optional<packed_table> o;
    if (pre_.has_observations) {
      o = pack(statements.observations, std::size_t{na} * n);
      check_rows(*o, "O", diagnostics_, [&](std::size_t r) {
        return "action " + pre_.label(space::actions, static_cast<std::uint32_t>(r / n)) + ", next state " +
               pre_.label(space::states, static_cast<std::uint32_t>(r % n));
      });
    }
    std::vector<real> rewards = expected_rewards(statements.rewards, pre_, t, o ? &*o : nullptr, diagnostics_);
    model_metadata meta;
    meta.state_names = pre_.states.names;
    meta.action_names = pre_.actions.names;
    if (pre_.has_observations) meta.observation_names = pre_.observations.names;
    meta.rewards_were_costs = pre_.costs;
    meta.source = diagnostics_.file;
    sparse_distribution start = pre_.start.empty() ? sparse_distribution::uniform(n) : std::move(pre_.start);
    sparse_mdp mdp(n, na, std::move(t.offsets), std::move(t.columns), std::move(t.values), std::move(rewards),
                   pre_.discount, std::move(start), std::move(meta));
    cassandra_model result;
    if (pre_.has_observations)
      result.model = sparse_pomdp(std::move(mdp), pre_.num_observations, std::move(o->offsets), std::move(o->columns),
                                  std::move(o->values));
    else
      result.model = std::move(mdp);
    result.rewards = std::move(statements.rewards);
    result.warnings = std::move(diagnostics_.warnings);
    return result;
  }

  cassandra_diagnostics diagnostics_;
  cassandra_lexer in_;
  cassandra_preamble pre_;
  std::function<void(const char*)> release_;
};

}  // namespace dtplan::io_detail
