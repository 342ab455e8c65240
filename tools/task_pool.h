#pragma once
// Commands run as child processes, at most `jobs` at a time, each once all the tasks it depends
// on have succeeded (`caustica bake-all`'s local runner: shard bakes, then their merge). A task
// whose dependency failed is skipped. Each task's stdout and stderr go to its log file.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace caustica::cli {

struct Task {
  std::vector<std::string> argv;      // argv[0]: the program
  std::vector<std::size_t> after;     // indices of the tasks it waits for (earlier in the list)
  std::string log;                    // file for its stdout and stderr
  std::function<void()> then;         // run in this process when it succeeded (may throw Error: it failed)
  enum class State { Waiting, Running, Done, Failed, Skipped } state = State::Waiting;
  double seconds = 0.0;
  std::string error;                  // Failed: the last line of its log, or the exception
};

// Runs every task; returns the number that did not succeed. `report` is called as each ends.
std::size_t runTasks(std::vector<Task>& tasks, int jobs, const std::function<void(const Task&)>& report);

}  // namespace caustica::cli
