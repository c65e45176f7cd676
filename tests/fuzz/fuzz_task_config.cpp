// libFuzzer target: the JSON task configuration must never crash or hang, and a configuration it
// accepts is sized before anything is built: a task past the budget is refused, never allocated.
#include <dtplan/io/task_config.hpp>
#include <dtplan/problems/catch_task.hpp>

#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const dtplan::task_config c =
        dtplan::parse_task_config(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
    const dtplan::uniform_grid<3> ws = dtplan::configured_workspace(c);
    (void)dtplan::check_task_size(c, ws, std::uint64_t{64} << 20);
  } catch (const dtplan::error&) {
  }
  return 0;
}
